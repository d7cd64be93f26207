"""Simulations: the steps of `gvcover run` bit for bit, the caller's velocities, the state,
Ctrl-C, callbacks, results and their files."""

from __future__ import annotations

import csv
import io
import json
import os
import pickle
import signal
import threading
import time

import numpy as np
import pytest
import shapely
from shapely.geometry import shape

import gvcover
from conftest import CASE_5_2_1, SCENARIOS, run_command

DISKS = SCENARIOS / "gv-square.toml"
FILES = ["final.toml", "final.json", "timeseries.csv", "trajectory.csv"]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def test_run_is_gvcover_run_on_section_5_2_case_1(tmp_path, gvcover_bin):
    """Every row of the time series, every file, byte for byte (the wall time aside)."""
    command_dir = tmp_path / "command"
    run_command(gvcover_bin, "run", CASE_5_2_1, "--out", command_dir, "--quiet")
    sc = gvcover.Scenario.load(CASE_5_2_1)
    sim = gvcover.Simulation(sc)
    res = sim.run()
    assert res.steps == 750 and sim.steps == 750
    assert sim.t == pytest.approx(150.0)
    rows = read_rows(command_dir / "timeseries.csv")
    assert rows[0] == ["t", "H", "coverage", "quality_ratio"]
    assert len(rows) == 752
    ts = res.timeseries
    for k, row in enumerate(rows[1:]):
        # Rust prints the shortest text that reads back to the same float: equal means equal bits.
        assert [float(x) for x in row] == [ts["t"][k], ts["H"][k], ts["coverage"][k], ts["quality_ratio"][k]]
    python_dir = tmp_path / "python"
    res.write(python_dir)
    for name in FILES:
        assert (python_dir / name).read_bytes() == (command_dir / name).read_bytes(), name
    a = json.loads((command_dir / "summary.json").read_text())
    b = json.loads((python_dir / "summary.json").read_text())
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b
    assert res.summary["steps"] == 750 and res.summary["interrupted"] is False
    # The trajectory array holds what trajectory.csv shows (angles there in degrees).
    traj = read_rows(command_dir / "trajectory.csv")[1:]
    assert res.trajectory.shape == (751, 6, 6)
    last = [r for r in traj if float(r[0]) == ts["t"][-1]]
    assert [float(x) for x in last[2][2:5]] == res.trajectory[-1, 2, :3].tolist()
    assert np.array_equal(res.trajectory[-1], sim.state)
    assert res.final_evaluation.to_json() + "\n" == (command_dir / "final.json").read_text()


def test_a_flown_run_writes_the_commands_files(tmp_path, gvcover_bin):
    text = (SCENARIOS / "paper" / "5.2-case1-square-flown.toml").read_text()
    path = tmp_path / "flown.toml"
    path.write_text(text.replace("duration = 150.0", "duration = 2.0"))
    sc = gvcover.Scenario.load(path)
    assert sc.duration == pytest.approx(2.0)
    run_command(gvcover_bin, "run", path, "--out", tmp_path / "command", "--quiet")
    res = gvcover.Simulation(sc).run()
    assert res.flight is not None and res.flight.shape == (11, 6, 6)
    res.write(tmp_path / "python")
    for name in FILES:
        assert (tmp_path / "python" / name).read_bytes() == (tmp_path / "command" / name).read_bytes(), name


def test_step_is_run_step_by_step():
    sc = gvcover.Scenario.load(CASE_5_2_1)
    by_run = gvcover.Simulation(sc).run(duration=2.0)
    sim = gvcover.Simulation(sc)
    infos = [sim.step() for _ in range(10)]
    assert [i["H"] for i in infos] == by_run.timeseries["H"][1:].tolist()
    assert [i["t"] for i in infos] == by_run.timeseries["t"][1:].tolist()
    assert np.array_equal(sim.state, by_run.trajectory[-1])
    assert sim.H == infos[-1]["H"] and sim.t == infos[-1]["t"]
    assert sim.evaluate().to_json() == by_run.final_evaluation.to_json()


def test_state_round_trip_and_validation():
    sim = gvcover.Simulation(gvcover.Scenario.load(CASE_5_2_1))
    sim.step()
    state = sim.state
    t = sim.t
    sim.state = state
    assert np.array_equal(sim.state, state) and sim.t == t
    sim.state = state.tolist()  # any array-like of numbers
    sim.state = state.astype(np.float32).astype(np.float64)  # another valid state
    assert np.array_equal(sim.state, state.astype(np.float32).astype(np.float64))
    sim.state = state
    bad = state.copy()
    bad[3, 4] = np.nan
    with pytest.raises(ValueError, match=r"^state: agent 3, tilt = NaN: must be a finite number$"):
        sim.state = bad
    bad = state.copy()
    bad[1, 5] = 1.2
    with pytest.raises(ValueError, match=r"^state: agent 1, half_fov = 1.2: must lie in \[0.26"):
        sim.state = bad
    bad = state.copy()
    bad[0, 0] = np.inf
    with pytest.raises(ValueError, match=r"^state: agent 0, x = inf: must be a finite number$"):
        sim.state = bad
    with pytest.raises(ValueError, match=r"shape \(6, 6\).*got shape \(6, 5\)"):
        sim.state = state[:, :5]
    with pytest.raises(ValueError, match=r"got an array of dtype <U"):
        sim.state = state.astype(str)
    with pytest.raises(ValueError, match=r"dtype complex128"):
        sim.state = state.astype(complex)
    with pytest.raises(ValueError):
        sim.state = None
    with pytest.raises(ValueError):
        sim.state = [[1, 2], [3]]
    with pytest.raises((TypeError, AttributeError)):
        del sim.state
    assert np.array_equal(sim.state, state)


def test_integer_states_are_converted():
    sim = gvcover.Simulation(gvcover.Scenario.load(DISKS))
    sim.state = np.array([[1, 1], [2, 2], [3, 3], [4, 4], [5, 5], [1, 5]], dtype=np.int32)
    assert sim.state.dtype == np.float64
    assert sim.state[4].tolist() == [5.0, 5.0]


def test_velocity_steps_apply_the_limits_and_name_bad_values():
    sc = gvcover.Scenario.load(CASE_5_2_1)
    sim = gvcover.Simulation(sc)
    v = np.zeros((6, 6))
    v[:, 2] = 1e6  # far too fast upward: clamped to z_max - r^z
    info = sim.step(velocity=v)
    assert info["t"] == pytest.approx(0.2) and sim.steps == 1
    assert np.allclose(sim.state[:, 2], 2.3 - 0.05, rtol=0, atol=1e-12)
    v[:, 2] = 0
    v[0, 0] = 1.0
    before = sim.state
    sim.step(velocity=v)
    assert sim.state[0, 0] == before[0, 0] + 0.2 * 1.0
    assert np.array_equal(sim.state[1:], before[1:])
    v[4, 3] = np.inf
    with pytest.raises(ValueError, match=r"^velocity: agent 4, pan = inf: must be a finite number$"):
        sim.step(velocity=v)
    v[4, 3] = 0
    v[5, 1] = 1e9
    with pytest.raises(ValueError, match=r"^velocity: agent 5, y = 1000000000: moves the agent"):
        sim.step(velocity=v)
    with pytest.raises(ValueError, match=r"^velocity: expected an array of numbers of shape \(6, 6\)"):
        sim.step(velocity=np.zeros((6, 2)))
    assert sim.steps == 2


def lloyd_velocity(ev, state, gain=1.0):
    """A Lloyd-like controller: each disk moves toward the centroid of its cell."""
    v = np.zeros_like(state)
    for i, cell in enumerate(ev.cells):
        geom = shape(cell)
        if geom.is_empty:
            continue
        c = geom.centroid
        v[i] = gain * (np.array([c.x, c.y]) - state[i])
    return v


def test_a_python_lloyd_controller_raises_coverage():
    sim = gvcover.Simulation(gvcover.Scenario.load(DISKS))
    start = sim.evaluate()
    for _ in range(60):
        ev = sim.evaluate()
        sim.step(velocity=lloyd_velocity(ev, sim.state))
    end = sim.evaluate()
    assert sim.steps == 60 and sim.t == pytest.approx(6.0)
    # Starting crowded in a corner, the disks spread over the square.
    assert end.coverage > 1.2 * start.coverage
    assert end.H > 2 * start.H
    spread = shapely.MultiPoint([tuple(p) for p in sim.state]).convex_hull.area
    assert spread > 1.0


def test_callback_can_stop_a_run_and_sees_the_simulation():
    sim = gvcover.Simulation(gvcover.Scenario.load(CASE_5_2_1))
    seen = []

    def callback(s):
        seen.append(s.t)
        assert s is sim
        return len(seen) < 3

    res = sim.run(callback=callback)
    assert res.steps == 3 and sim.steps == 3
    assert res.summary["interrupted"] is True and res.summary["steps"] == 3
    assert seen == res.timeseries["t"][1:].tolist()
    # A callback returning None does not stop; the rest of the scenario's duration remains.
    res = sim.run(duration=1.0, callback=lambda s: None)
    assert res.steps == 5 and sim.steps == 8


def test_callback_exceptions_propagate_and_leave_the_simulation_usable():
    sim = gvcover.Simulation(gvcover.Scenario.load(CASE_5_2_1))

    def callback(s):
        raise RuntimeError("mine")

    with pytest.raises(RuntimeError, match="mine"):
        sim.run(callback=callback)
    assert sim.steps == 1
    sim.step()
    assert sim.steps == 2


def test_ctrl_c_interrupts_a_run_promptly_and_leaves_it_usable():
    text = CASE_5_2_1.read_text().replace("duration = 150.0", "duration = 3000.0")
    sim = gvcover.Simulation(gvcover.Scenario.from_toml(text))
    assert sim.steps_planned == 15000
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run()
    finally:
        timer.cancel()
    elapsed = time.monotonic() - started
    assert elapsed < 10.0
    assert 0 < sim.steps < 15000
    steps = sim.steps
    sim.step()
    assert sim.steps == steps + 1
    assert sim.t == pytest.approx((steps + 1) * 0.2)


def test_duration_must_be_a_whole_number_of_steps():
    sim = gvcover.Simulation(gvcover.Scenario.load(CASE_5_2_1))
    with pytest.raises(ValueError, match=r"^duration: must be a whole multiple of the step dt = 0.2 s"):
        sim.run(duration=0.3)
    with pytest.raises(ValueError, match=r"^duration: must be a finite number"):
        sim.run(duration=-1.0)
    with pytest.raises(ValueError, match=r"^duration: must be a finite number"):
        sim.run(duration=float("nan"))
    res = sim.run(duration=0.0)
    assert res.steps == 0 and res.trajectory.shape == (1, 6, 6)


def test_a_scenario_without_control_is_a_value_error():
    text = "name = 'one'\n[region]\nouter = [[0, 0], [2, 0], [2, 2], [0, 2]]\n[sensor]\nkind = 'disk'\n[[agents]]\nposition = [1, 1]\nradius = 0.5\n"
    with pytest.raises(ValueError, match=r"^scenario: the scenario has no \[control\] table"):
        gvcover.Simulation(gvcover.Scenario.from_toml(text))
    with pytest.raises(TypeError):
        gvcover.Simulation("scenarios/gv-square.toml")


def test_results_pickle_and_write_the_same_files(tmp_path):
    res = gvcover.Simulation(gvcover.Scenario.load(DISKS)).run(duration=1.0)
    back = pickle.loads(pickle.dumps(res))
    for k, v in res.timeseries.items():
        assert np.array_equal(back.timeseries[k], v)
    assert np.array_equal(back.trajectory, res.trajectory)
    assert back.summary == res.summary
    res.write(tmp_path / "a")
    back.write(tmp_path / "b")
    for name in FILES + ["summary.json"]:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    with pytest.raises(FileExistsError, match="force=True"):
        res.write(tmp_path / "a")
    res.write(tmp_path / "a", force=True)
    ts = list(csv.reader(io.StringIO((tmp_path / "a" / "timeseries.csv").read_text())))
    assert len(ts) == 1 + 11
    assert not list((tmp_path / "a").glob(".*partial"))


def test_write_to_an_impossible_place_is_an_os_error(tmp_path):
    res = gvcover.Simulation(gvcover.Scenario.load(DISKS)).run(duration=0.1)
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(OSError):
        res.write(blocker / "out")
