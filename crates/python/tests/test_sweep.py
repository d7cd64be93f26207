"""`gvcover.sweep`: the same rows as `gvcover sweep`, locally and on a Dask cluster that loses a
worker mid-sweep, and the same output directory."""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from pathlib import Path

import pytest

import gvcover
from conftest import SCENARIOS, run_command

BASE = SCENARIOS / "planning-square.toml"

# Three durations, two zoom gains, two seeds: twelve short runs of the paper's square.
GRID = """
[[axis]]
field = "control.duration"
values = [1.0, 2.0, 3.0]
[[axis]]
field = "control.gains.zoom"
values = [0.0005, 0.005]
[ensemble]
seeds = 2
perturb_m = 1e-9
"""


def sweep_file(tmp_path: Path, body: str = GRID, name: str = "py-sweep") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(f"base = {json.dumps(str(BASE))}\nname = {json.dumps(name)}\n{body}")
    return path


def command_rows(gvcover_bin: Path, file: Path, out: Path) -> list[dict]:
    run_command(gvcover_bin, "sweep", file, "--out", out, "--quiet", "--jobs", "2")
    rows = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    for r in rows:
        r.pop("wall_time_s")
    return rows


@pytest.fixture(scope="module")
def grid(tmp_path_factory: pytest.TempPathFactory, gvcover_bin: Path) -> tuple[Path, list[dict]]:
    tmp = tmp_path_factory.mktemp("sweep")
    file = sweep_file(tmp)
    return file, command_rows(gvcover_bin, file, tmp / "command")


def test_local_sweep_gives_the_command_s_rows(grid: tuple[Path, list[dict]]) -> None:
    file, expected = grid
    rows = gvcover.sweep(file, jobs=2)
    assert len(expected) == 12
    assert rows == expected
    assert all("wall_time_s" not in r for r in rows)
    assert len({r["run_id"] for r in rows}) == 12
    # The parameters reached the runs: longer runs take more steps.
    steps = {r["params"]["control.duration"]: r["steps"] for r in rows}
    assert steps == {1.0: 5, 2.0: 10, 3.0: 15}


def test_a_dict_is_a_sweep_file_with_base_relative_to_the_current_directory(
    grid: tuple[Path, list[dict]], monkeypatch: pytest.MonkeyPatch
) -> None:
    _, expected = grid
    monkeypatch.chdir(SCENARIOS)
    spec = {
        "base": "planning-square.toml",
        "name": "py-sweep",
        "axis": [
            {"field": "control.duration", "values": [1.0, 2.0, 3.0]},
            {"field": "control.gains.zoom", "values": [0.0005, 0.005]},
        ],
        "ensemble": {"seeds": 2, "perturb_m": 1e-9},
    }
    rows = gvcover.sweep(spec, jobs=1)
    # The same runs (ids hash the parameters and seed, not the file's name).
    assert rows == expected


def test_out_is_the_command_s_directory_and_resumes(
    tmp_path: Path, grid: tuple[Path, list[dict]]
) -> None:
    file, expected = grid
    out = tmp_path / "out"
    rows = gvcover.sweep(file, out=out, jobs=2)
    assert rows == expected
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["shard"] == "0/1" and len(meta["run_ids"]) == 12
    written = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert [r["run_id"] for r in written] == [r["run_id"] for r in expected]
    header = (out / "results.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["run_id", "seed", "control.duration", "control.gains.zoom"]

    # Drop the last four rows and cut the fifth-last in half, as a kill would leave it: the next
    # call makes exactly those runs again and ends with the same table.
    lines = (out / "results.jsonl").read_text().splitlines(keepends=True)
    (out / "results.jsonl").write_text("".join(lines[:7]) + lines[7][: len(lines[7]) // 2])
    made: list[str] = []
    original = gvcover._sweep._run_task

    def counting(task: str) -> str:
        made.append(task)
        return original(task)

    gvcover._sweep._run_task = counting
    try:
        again = gvcover.sweep(file, out=out, jobs=2)
    finally:
        gvcover._sweep._run_task = original
    assert len(made) == 5
    assert again == expected


def test_another_sweep_s_directory_is_refused(tmp_path: Path, grid: tuple[Path, list[dict]]) -> None:
    file, _ = grid
    out = tmp_path / "out"
    gvcover.sweep(sweep_file(tmp_path, GRID.replace("3.0]", "4.0]"), "other"), out=out, jobs=2)
    with pytest.raises(gvcover.SweepError, match="another sweep"):
        gvcover.sweep(file, out=out)


def test_bad_sweeps_are_refused_before_anything_runs(tmp_path: Path) -> None:
    with pytest.raises(gvcover.SweepError, match=r"control\.gains\.zoom.*non-negative|gains"):
        gvcover.sweep(sweep_file(tmp_path, GRID.replace("0.005]", "-1.0]")))
    with pytest.raises(gvcover.SweepError, match="no_such_field"):
        gvcover.sweep(
            sweep_file(tmp_path, '[[axis]]\nfield = "control.no_such_field"\nvalues = [1.0]\n')
        )
    with pytest.raises(FileNotFoundError):
        gvcover.sweep(tmp_path / "missing.toml")
    with pytest.raises(gvcover.SweepError, match="base"):
        gvcover.sweep({"name": "x", "axis": []})
    with pytest.raises(TypeError, match="path_or_dict"):
        gvcover.sweep(42)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="jobs"):
        gvcover.sweep(sweep_file(tmp_path), jobs=0)


def test_dask_cluster_survives_a_killed_worker(
    grid: tuple[Path, list[dict]], gvcover_bin: Path, tmp_path: Path
) -> None:
    distributed = pytest.importorskip("distributed")
    file, expected = grid
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        silence_logs=50,
    ) as cluster, distributed.Client(cluster) as client:
        assert gvcover.sweep(file, client=client) == expected

        # Longer runs (200 to 300 steps), so that a worker is killed while it runs one.
        slow = sweep_file(
            file.parent, GRID.replace("[1.0, 2.0, 3.0]", "[40.0, 50.0, 60.0]"), "py-sweep-slow"
        )
        out = tmp_path / "dask-out"
        pids = list(client.run(os.getpid).values())
        assert len(pids) == 2
        killed: list[int] = []
        done_at_kill: list[int] = []

        def kill_one() -> None:
            # Kill a worker as soon as it is running a task of the sweep, and note how many runs
            # were recorded then (out= appends each row as it arrives).
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline:
                busy = [w for w, tasks in client.processing().items() if tasks]
                if busy:
                    pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
                    results = out / "results.jsonl"
                    done = len(results.read_text().splitlines()) if results.exists() else 0
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                    done_at_kill.append(done)
                    return
                time.sleep(0.02)

        killer = threading.Thread(target=kill_one)
        killer.start()
        rows = gvcover.sweep(slow, client=client, out=out)
        killer.join()
        assert killed, "no worker was busy: nothing was killed"
        # Killed mid-sweep: runs were still to come.
        assert done_at_kill[0] < 12, done_at_kill
        # The nanny restarted the killed worker: a new process.
        assert killed[0] not in client.run(os.getpid).values()

    by_id = {r["run_id"]: r for r in rows}
    assert len(rows) == 12 and len(by_id) == 12
    assert all(r["error"] is None for r in rows)
    # Complete and identical to the command's table of the same sweep.
    assert rows == command_rows(gvcover_bin, slow, slow.parent / "slow-command")
