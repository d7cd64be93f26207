"""Scenarios: loading, validation errors, the TOML round trip, the gradient."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest

import gvcover
from conftest import (
    CASE_5_2_1,
    REPO,
    SCENARIOS,
    reads_other_files,
    run_command,
    shipped_scenarios,
)

SQUARE = SCENARIOS / "planning-square.toml"
DISKS = SCENARIOS / "gv-square.toml"


def test_load_reads_the_fields_of_the_file():
    sc = gvcover.Scenario.load(SQUARE)
    assert sc.name == "planning-square"
    assert sc.sensor == "ptz"
    assert sc.partition == "quality"
    assert sc.n_agents == 6
    assert sc.state.shape == (6, 6)
    assert sc.state.dtype == np.float64
    assert sc.state_components == ("x", "y", "z", "pan", "tilt", "half_fov")
    assert sc.law == "gradient"
    assert sc.dt == pytest.approx(0.2)
    assert sc.duration == pytest.approx(150.0)
    disks = gvcover.Scenario.load(str(DISKS))
    assert (disks.sensor, disks.partition, disks.n_agents) == ("disk", "gv", 6)
    assert disks.state.shape == (6, 2)
    # The first agent of gv-square.toml is at [0.3, 0.3].
    assert disks.state[0].tolist() == [0.3, 0.3]


def test_state_angles_are_the_files_degrees_in_radians():
    sc = gvcover.Scenario.load(SQUARE)
    text = SQUARE.read_text()
    import tomllib

    agents = tomllib.loads(text)["agents"]
    for row, agent in zip(sc.state, agents):
        assert row[:3].tolist() == agent["position"]
        assert row[5] == np.radians(agent["half_fov_deg"])


@pytest.mark.parametrize("path", shipped_scenarios(), ids=lambda p: p.name)
def test_to_toml_round_trip_evaluates_identically(path):
    if reads_other_files(path):
        # Known limit: from_toml has no directory to resolve the relative file from.
        pytest.skip("names a file relative to the scenario; from_toml(text) has no directory")
    sc = gvcover.Scenario.load(path)
    again = gvcover.Scenario.from_toml(sc.to_toml())
    assert again.evaluate().to_json() == sc.evaluate().to_json()


def test_a_changed_state_survives_pickle_exactly():
    sc = gvcover.Scenario.load(SQUARE)
    state = sc.state
    state[:, 3] += 0.123456789  # pan, no limit
    state[:, 4] = np.nextafter(state[:, 4], 1.0)
    moved = sc.with_state(state)
    back = pickle.loads(pickle.dumps(moved))
    assert np.array_equal(back.state, state)
    assert back.evaluate().to_json() == moved.evaluate().to_json()
    assert back.to_toml() == moved.to_toml()


def test_missing_file_is_file_not_found():
    missing = REPO / "no-such-scenario.toml"
    with pytest.raises(FileNotFoundError) as info:
        gvcover.Scenario.load(missing)
    assert info.value.filename == str(missing)
    assert "no-such-scenario.toml" in str(info.value)


def test_a_directory_is_an_os_error():
    with pytest.raises(OSError):
        gvcover.Scenario.load(SCENARIOS)


def test_path_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError):
        gvcover.Scenario.load(42)
    with pytest.raises(TypeError):
        gvcover.Scenario.from_toml(b"name = 'x'")


def test_invalid_scenario_raises_scenario_error_with_the_commands_text(tmp_path, gvcover_bin):
    text = SQUARE.read_text().replace("half_fov_deg = 20.0", "half_fov_deg = 40.0", 1)
    text = text.replace("tilt_max_deg = 30.0", "tilt_max_deg = nan", 1)
    assert text != SQUARE.read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(gvcover.ScenarioError) as info:
        gvcover.Scenario.load(bad)
    error = info.value
    assert isinstance(error, ValueError)
    process = run_command(gvcover_bin, "eval", bad, check=False)
    assert process.returncode == 2
    assert process.stderr == f"error: {error}\n"
    assert len(error.problems) >= 1
    for p in error.problems:
        assert set(p) == {"line", "column", "field", "value", "message"}
        assert isinstance(p["line"], int) and p["line"] >= 1
        assert isinstance(p["column"], int) and p["column"] >= 1
        assert str(p["line"]) in str(error)
    assert any(p["field"] == "sensor.tilt_max_deg" for p in error.problems)


def test_from_toml_reports_problems_under_string():
    with pytest.raises(gvcover.ScenarioError) as info:
        gvcover.Scenario.from_toml("name = 1\n[region\n")
    assert str(info.value).startswith("<string>:")
    assert info.value.problems[0]["message"].startswith("TOML syntax error")
    with pytest.raises(gvcover.ScenarioError) as info:
        gvcover.Scenario.from_toml(DISKS.read_text().replace("radius = 0.45", "radius = -0.45"))
    (p,) = info.value.problems
    assert p["field"] == "agents[0].radius"
    assert p["value"] == "-0.45"
    assert p["message"] == "must not be negative"
    assert str(info.value) == f"<string>:{p['line']}:{p['column']}: agents[0].radius = -0.45: must not be negative"


def test_scenario_error_pickles_with_its_problems():
    with pytest.raises(gvcover.ScenarioError) as info:
        gvcover.Scenario.from_toml("name = 1\n")
    back = pickle.loads(pickle.dumps(info.value))
    assert isinstance(back, gvcover.ScenarioError)
    assert back.problems == info.value.problems
    assert str(back) == str(info.value)


@pytest.mark.parametrize("path", [CASE_5_2_1, DISKS], ids=lambda p: p.name)
def test_gradient_is_the_reports_gradient(path):
    sc = gvcover.Scenario.load(path)
    g = sc.gradient()
    report = json.loads(sc.evaluate().to_json())
    keys = ["x", "y", "z", "pan", "tilt", "zoom"] if sc.sensor == "ptz" else ["x", "y"]
    assert g.shape == (sc.n_agents, len(keys))
    expected = np.array([[a["gradient"][k] for k in keys] for a in report["agents"]])
    assert np.array_equal(g, expected)
    assert np.abs(g).max() > 0


def test_with_state_validates_against_the_limits():
    sc = gvcover.Scenario.load(SQUARE)
    state = sc.state
    state[2, 2] = 100.0
    with pytest.raises(ValueError, match=r"^state: agent 2, z = 100: must lie in \[0.3, 2.3\] m"):
        sc.with_state(state)
    with pytest.raises(ValueError, match=r"^state: expected an array of numbers of shape \(6, 6\)"):
        sc.with_state(state[:, :2])
