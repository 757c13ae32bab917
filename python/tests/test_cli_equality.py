"""The Python results equal the CLI's to the last bit: the same configuration through
``flagella <verb>`` (the release binary) and through the Python function gives identical
numbers (float ``==``, not a tolerance) and, where files are written, identical bytes."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

import flagella
from conftest import read_csv_columns, read_json


# Keys that measure the run rather than its result (wall time): not compared.
VOLATILE = {"timing_s"}


def assert_identical(got, expected, where="result"):
    """Exact equality of nested dicts, lists, floats and numpy arrays (but VOLATILE keys)."""
    if isinstance(got, np.ndarray):
        expected = np.asarray(expected, dtype=got.dtype)
        assert got.shape == expected.shape, where
        assert np.array_equal(got, expected), f"{where}: {got} != {expected}"
    elif isinstance(got, dict):
        assert isinstance(expected, dict), where
        got = {k: v for k, v in got.items() if k not in VOLATILE}
        expected = {k: v for k, v in expected.items() if k not in VOLATILE}
        assert list(sorted(got)) == list(sorted(expected)), f"{where}: keys {sorted(got)} != {sorted(expected)}"
        for k in got:
            assert_identical(got[k], expected[k], f"{where}.{k}")
    elif isinstance(got, list):
        assert isinstance(expected, list) and len(got) == len(expected), where
        for i, (a, b) in enumerate(zip(got, expected)):
            assert_identical(a, b, f"{where}[{i}]")
    else:
        assert type(got) is type(expected) and got == expected, f"{where}: {got!r} != {expected!r}"


RESISTANCE_CONFIGS = ["examples/table1_flagellum.toml", "python/tests/data/paper_pair_resistance.toml"]


@pytest.mark.parametrize("name", RESISTANCE_CONFIGS)
def test_resistance_equals_the_cli(cli, repo, name):
    path = repo / name
    expected = json.loads(cli("resistance", path))
    got = flagella.resistance(path)
    assert got["resistance"].shape == (6, 6) and got["resistance"].dtype == np.float64
    assert_identical(got, expected)
    # The same configuration as TOML text, as a str path and as a dict.
    text = path.read_text()
    assert_identical(flagella.resistance(text), expected)
    assert_identical(flagella.resistance(str(path)), expected)
    assert_identical(flagella.resistance(tomllib.loads(text)), expected)


@pytest.mark.parametrize("name", ["short_pivot.toml", "short_free.toml", "short_clamped.toml"])
def test_run_equals_the_cli(cli, data, tmp_path, name):
    config = data / name
    cli("run", config, "--out", tmp_path / "cli")
    result = flagella.run(config, out=tmp_path / "py")
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    assert_identical(result.summary, read_json(cli_dir / "summary.json"), "summary")
    columns = read_csv_columns(cli_dir / "timeseries.csv")
    assert list(result.timeseries) == list(columns)
    for name, values in columns.items():
        assert_identical(result.timeseries[name], values, name)
    # The data files are the CLI's, byte for byte (the CLI adds its plots).
    cli_files = {p.relative_to(cli_dir) for p in cli_dir.rglob("*") if p.is_file()}
    py_files = {p.relative_to(py_dir) for p in py_dir.rglob("*") if p.is_file()}
    plots = {p for p in cli_files if p.suffix in (".png", ".svg")}
    assert py_files == cli_files - plots
    # summary.json is equal as JSON but for its wall-clock timing_s (compared above).
    for f in py_files - {Path("manifest.json"), Path("summary.json")}:
        assert (py_dir / f).read_bytes() == (cli_dir / f).read_bytes(), f
    # Without `out` nothing is written and the numbers are the same.
    again = flagella.run(config)
    assert again.out is None
    assert_identical(again.summary, result.summary)


def test_the_default_run_is_the_clis_default(cli, tmp_path):
    # The built-in default is the paper's robot for 15 s: compare a part that is cheap,
    # the default configuration (config_used.toml), through a run of the shortest length.
    cli("run", "--out", tmp_path / "cli")
    result = flagella.run(None, out=tmp_path / "py")
    assert_identical(result.summary, read_json(tmp_path / "cli" / "summary.json"))
    assert (tmp_path / "py" / "config_used.toml").read_bytes() == (
        tmp_path / "cli" / "config_used.toml"
    ).read_bytes()


@pytest.mark.parametrize("name", ["short_pivot.toml", "short_clamped.toml"])
def test_modes_equal_the_cli(cli, data, name):
    expected = json.loads(cli("modes", data / name, "--json"))
    assert_identical(flagella.modes(data / name), expected)


def test_control_equals_the_cli(cli, data, tmp_path):
    config = data / "short_pid.toml"
    cli("control", config, "--out", tmp_path / "cli")
    result = flagella.control(config, out=tmp_path / "py")
    assert result.kind == "control"
    assert_identical(result.summary, read_json(tmp_path / "cli" / "summary.json"), "summary")
    columns = read_csv_columns(tmp_path / "cli" / "timeseries.csv")
    assert list(result.timeseries) == list(columns)
    for name, values in columns.items():
        assert_identical(result.timeseries[name], values, name)
    for f in ["timeseries.csv", "summary.json", "config_used.toml"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f


def test_the_object_api_is_the_same_run(cli, data, tmp_path):
    simulation = flagella.Simulation(
        flagella.Robot.paper(),
        discretization={"segment_length": 0.01},
        time={"duration": 1.5, "dt": 0.01, "vtk_every": 50},
    )
    result = simulation.run()
    # The same as the functional API on the equivalent file and on the simulation's config ...
    assert_identical(result.summary, flagella.run(data / "short_pivot.toml").summary)
    assert_identical(result.summary, flagella.run(simulation.config).summary)
    # ... as a run with the duration and step given to run() ...
    shorter = flagella.Simulation(flagella.Robot.paper(), discretization={"segment_length": 0.01},
                                  time={"vtk_every": 50})
    assert_identical(shorter.run(duration=1.5, dt=0.01).summary, result.summary)
    # ... and as the CLI on the simulation's own TOML.
    path = tmp_path / "simulation.toml"
    path.write_text(simulation.to_toml())
    cli("run", path, "--out", tmp_path / "cli")
    assert_identical(result.summary, read_json(tmp_path / "cli" / "summary.json"))
    for name, values in read_csv_columns(tmp_path / "cli" / "timeseries.csv").items():
        assert_identical(result.timeseries[name], values, name)


def test_robot_resistance_is_the_resistance_of_its_flagella(data):
    # The paper robot's flagella at their initial phases are the filaments of the config.
    expected = flagella.resistance(data / "paper_pair_resistance.toml")
    assert_identical(flagella.Robot.paper().resistance(), expected)
