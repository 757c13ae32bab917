"""The object API: robots, simulations and the pivot stepper."""

from __future__ import annotations

import math

import numpy as np
import pytest

import flagella


def test_robots_describe_their_flagella():
    paper = flagella.Robot.paper()
    assert paper.count == 2
    four = flagella.Robot(
        [{"position": [x, y, 0.0215], "omega": -20.94} for x, y in [(0.011, 0.011), (-0.011, 0.011),
                                                                     (-0.011, -0.011), (0.011, -0.011)]],
        head={"mass": 0.12},
    )
    assert four.count == 4
    assert four.config["head"] == {"mass": 0.12}
    k = four.resistance()["resistance"]
    assert k.shape == (6, 6) and k[2, 2] > 0
    # A pair with the shorthand tables: wider spacing, faster.
    wide = flagella.Robot.pair(flagella={"spacing": 0.03}, spin={"omega": [10.0, -10.0]})
    assert wide.count == 2
    k1 = flagella.Robot.paper().resistance(phase=[0.5, 1.0], reference_point=[0.0, 0.0, 0.05])
    assert k1["reference_point"] == [0.0, 0.0, 0.05]
    rft = paper.resistance(model="rft-lighthill", fluid={"viscosity": 2.0})
    assert rft["model"] == "rft-lighthill" and rft["viscosity_Pa_s"] == 2.0


def test_a_simulation_runs_modes_and_resistance():
    simulation = flagella.Simulation(
        setup="clamped", discretization={"segment_length": 0.01}, time={"duration": 0.2, "vtk_every": 0}
    )
    result = simulation.run()
    assert result.summary["setup"] == "clamped"
    t = result.timeseries["time_s"]
    assert t[0] == 0.0 and math.isclose(t[-1], 0.2)
    assert all(isinstance(v, np.ndarray) and v.shape == t.shape for v in result.timeseries.values())
    modes = simulation.modes()
    assert [m["mode"] for m in modes["modes"]] == [1, 2, 3, 4]
    assert simulation.resistance()["nodes"] > 0
    assert "setup = \"clamped\"" in simulation.to_toml()


def test_stepping_the_motors_own_rates_follows_the_run():
    simulation = flagella.Simulation(
        discretization={"segment_length": 0.01}, time={"duration": 0.5, "dt": 0.01, "vtk_every": 0}
    )
    run = simulation.run()
    stepper = simulation.stepper()
    assert stepper.dt == 0.01 and stepper.steps == 0 and stepper.pitch == 0.0
    pitch = [stepper.step([20.94, -20.94])["pitch_rad"] for _ in range(50)]
    np.testing.assert_allclose(pitch, run.timeseries["pitch_rad"][1:], rtol=1e-9, atol=1e-15)
    sample = stepper.sample()
    assert sample["force_N"].shape == (2, 3)
    assert math.isclose(sample["time_s"], 0.5)
    assert stepper.righting_stiffness > 0


def test_an_external_torque_tilts_the_robot_at_rest():
    # The motors at rest: one solve for the whole run (the phases stay); 30 s, about 13
    # relaxation times c / (m g r_m).
    stepper = flagella.Simulation(time={"dt": 0.1, "duration": 30.0}).stepper(omega=[0.0, 0.0])
    for _ in range(300):
        sample = stepper.step([0.0, 0.0], torque=1e-4)
    # Quasi-steady: k sin(beta) = tau.
    assert sample["torque_y_N_m"] == pytest.approx(0.0, abs=1e-15)
    assert math.sin(stepper.pitch) == pytest.approx(1e-4 / stepper.righting_stiffness, rel=1e-4)
