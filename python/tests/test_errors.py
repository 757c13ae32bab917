"""Errors from Python: a configuration error names the field and, for TOML text or a file,
its line; numerical and control failures have their own exceptions."""

from __future__ import annotations

import pytest

import flagella

BAD_VISCOSITY = """model = "rss"

[fluid]
viscosity = -1.0

[[filament]]
shape = "rod"
length = 0.1
filament_radius = 0.001
"""


def test_a_range_error_names_the_field_and_its_line(tmp_path):
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.resistance(BAD_VISCOSITY)
    e = caught.value
    assert e.field == "fluid.viscosity"
    assert (e.line, e.column) == (4, 13)
    assert e.value == "-1"
    assert "fluid.viscosity" in str(e) and "line 4" in str(e)
    # From a file, the path is named too.
    path = tmp_path / "bad.toml"
    path.write_text(BAD_VISCOSITY)
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.resistance(path)
    assert (caught.value.field, caught.value.line, caught.value.path) == ("fluid.viscosity", 4, str(path))
    assert isinstance(caught.value, flagella.FlagellaError)


def test_an_unknown_key_is_named_with_its_line():
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.run("[fluid]\nviscosity = 1.0\nviscosty = 2.0\n")
    e = caught.value
    assert e.field == "fluid.viscosty"
    assert e.line == 3
    assert "viscosty" in str(e)


def test_a_wrong_type_in_an_array_of_tables_is_located():
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.run('[[flagellum]]\nposition = [0.0, 0.0, 0.03]\n\n[[flagellum]]\npitch = "long"\n')
    assert caught.value.field == "flagellum[1].pitch"
    assert caught.value.line == 5


def test_a_dict_config_error_names_the_field_without_a_line():
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.run({"time": {"dt": 0.0}})
    assert caught.value.field == "time.dt"
    assert caught.value.line is None
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.run({"time": {"dtt": 0.01}})
    assert caught.value.field == "time.dtt"
    assert caught.value.line is None
    assert "line" not in str(caught.value)


def test_the_object_api_names_the_field():
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.Robot([{"position": [0.0, 0.0, 0.03], "helix_radius": -0.01}])
    assert caught.value.field == "flagellum[0].helix_radius"
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.Simulation(flagella.Robot.paper(), fluid={"viscosity": float("nan")})
    assert caught.value.field == "fluid.viscosity"
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.Robot.paper().resistance(phase=[0.0])
    assert caught.value.field == "phase"
    stepper = flagella.Simulation(time={"dt": 0.01}).stepper()
    with pytest.raises(flagella.ConfigError) as caught:
        stepper.step([1.0, 2.0, 3.0])
    assert caught.value.field == "omega"
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.Simulation(setup="free").stepper()
    assert caught.value.field == "setup"


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        flagella.resistance(tmp_path / "absent.toml")
    with pytest.raises(TypeError):
        flagella.resistance(42)


def test_an_ill_conditioned_system_is_a_solve_error():
    config = BAD_VISCOSITY.replace("viscosity = -1.0", "viscosity = 1.0").replace(
        'model = "rss"', 'model = "rss"\n[discretization]\nmax_condition = 2.0'
    )
    with pytest.raises(flagella.SolveError, match="ill-conditioned"):
        flagella.resistance(config)


def test_an_unreachable_reference_is_a_control_error():
    with pytest.raises(flagella.ControlError) as caught:
        flagella.control(
            {
                "discretization": {"segment_length": 0.01},
                "time": {"duration": 1.0},
                "control": {
                    "controller": "open-loop",
                    "reference": [[0.0, 1.2], [1.0, 1.2]],
                    "max_spin_rate": 5.0,
                    "identification_samples": 8,
                },
            }
        )
    assert caught.value.achievable is not None


def test_a_target_beyond_the_largest_held_tilt_is_refused_with_that_tilt():
    # The paper's 2 mm offset: the torque balance holds at most ~20 deg of tilt at 30 rad/s
    # (docs/optimal_control.md section 5); (1, 1, 1) is 54.7 deg away.
    with pytest.raises(flagella.ControlError) as caught:
        flagella.control(
            {
                "setup": "free",
                "head": {"com_offset": 0.002},
                "time": {"duration": 1.0},
                "control": {
                    "controller": "optimal",
                    "target_direction": [1.0, 1.0, 1.0],
                    "planning_samples": 4,
                },
            }
        )
    tilt = caught.value.achievable
    assert tilt is not None and 0.25 < tilt < 0.45
    assert "largest tilt that can be held" in str(caught.value)
