"""The head surface and the wall of run configs pass through the binding's config text
(docs/bodies.md section 8)."""

from __future__ import annotations

import pytest

import flagella


def test_a_wall_through_the_head_is_refused_by_name():
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.run({"wall": {"point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0]}})
    assert caught.value.field == "wall.point"
    with pytest.raises(flagella.ConfigError) as caught:
        flagella.run({"head": {"hydrodynamics": "surface", "resolution": 2}})
    assert caught.value.field == "head.resolution"


def test_a_surface_head_run_reports_the_head_load():
    result = flagella.run(
        {
            "head": {"hydrodynamics": "surface", "resolution": 3},
            "time": {"duration": 0.02, "dt": 0.01, "vtk_every": 0},
        }
    )
    assert "mean_head_force_z_N" in result.summary
    assert abs(result.summary["mean_torque_y_N_m"]) > 0.0
