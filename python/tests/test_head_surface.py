"""The head surface and the wall of run configs pass through the binding's config text
(docs/bodies.md section 8)."""

from __future__ import annotations

import json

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


def test_flow_equals_the_cli_and_is_indexed_by_the_axes(cli, tmp_path):
    import numpy as np

    config = {"head": {"resolution": 3}}
    config_path = tmp_path / "flow.toml"
    config_path.write_text("[head]\nresolution = 3\n")
    cli("flow", config_path, "--out", tmp_path / "cli", "--points", "7", "--time", "0.1")
    field = flagella.flow(config, time=0.1, points=7, out=tmp_path / "py")
    # The same files, byte for byte, and flow.json's keys in the dict.
    for name in ["flow.vti", "flow.json"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    summary = json.loads((tmp_path / "cli" / "flow.json").read_text())
    for key, value in summary.items():
        assert field[key] == value, key
    nx, ny, nz = summary["grid_dims"]
    velocity = field["velocity_m_s"]
    assert velocity.shape == (nx, ny, nz, 3) and velocity.dtype == np.float64
    assert [len(field[a]) for a in ["x_m", "y_m", "z_m"]] == [nx, ny, nz]
    assert np.max(np.linalg.norm(velocity, axis=-1)) == summary["max_speed_m_per_s"]
    # Index order: the flow is zero exactly at the grid points inside the head (a cylinder
    # about z_B of radius 25 mm and height 43 mm centred on the origin), which the axes locate.
    x, y, z = np.meshgrid(field["x_m"], field["y_m"], field["z_m"], indexing="ij")
    inside = (np.hypot(x, y) < 0.025 * 0.99) & (np.abs(z) < 0.0215 * 0.99)
    outside = (np.hypot(x, y) > 0.025 * 1.01) | (np.abs(z) > 0.0215 * 1.01)
    speed = np.linalg.norm(velocity, axis=-1)
    assert inside.any() and np.all(speed[inside] == 0.0)
    assert np.all(speed[outside] > 0.0)
