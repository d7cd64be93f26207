"""``gvcover.sweep``: the runs of a sweep file, locally or over a Dask cluster.

The plan (every run of the sweep, validated before anything runs), the runs and the output
directory are the Rust runner's, exactly as ``gvcover sweep`` has them; this module only
schedules. Each run is a self-contained task (the base scenario's text, the run's parameters and
seed), so a Dask worker needs nothing but this package and the files the base scenario names (on
a cluster: a file system the workers share).
"""

from __future__ import annotations

import json
import os
import sys
import time
import warnings
from concurrent.futures import ThreadPoolExecutor, as_completed
from typing import Any, Callable

from . import _gvcover


def _run_task(task: str) -> str:
    """Runs one task of a sweep plan; its ``results.jsonl`` line. What Dask workers call."""
    return _gvcover._run_task(task)


def _plan(path_or_dict: Any) -> Any:
    if isinstance(path_or_dict, dict):
        try:
            text = json.dumps(path_or_dict, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise _gvcover.SweepError(
                f"<sweep dict>: not a sweep file's fields (TOML values only): {e}"
            ) from None
        return _gvcover._SweepPlan.from_json(text)
    if isinstance(path_or_dict, (str, os.PathLike)):
        return _gvcover._SweepPlan.load(os.fspath(path_or_dict))
    raise TypeError(
        "path_or_dict: expected a sweep file's path (str or os.PathLike) or a dict of its "
        f"fields, got {type(path_or_dict).__name__}"
    )


class _Progress:
    """``sweep NAME: k/N runs, F failed, ETA …`` on stderr, at most twice a second."""

    def __init__(self, name: str, total: int, done: int, show: bool) -> None:
        self.name, self.total, self.done, self.show = name, total, done, show
        self.failed = 0
        self.started = time.monotonic()
        self.first = done
        self.last = 0.0

    def __call__(self, row: dict[str, Any]) -> None:
        self.done += 1
        self.failed += row.get("error") is not None
        now = time.monotonic()
        if not self.show or (now - self.last < 0.5 and self.done < self.total):
            return
        self.last = now
        made = self.done - self.first
        eta = (now - self.started) / made * (self.total - self.done) if made else 0.0
        end = "\n" if self.done == self.total else ""
        print(
            f"\rsweep {self.name}: {self.done}/{self.total} runs, {self.failed} failed, "
            f"ETA {eta:.0f} s ",
            end=end,
            file=sys.stderr,
            flush=True,
        )


def _local(todo: list[tuple[str, str]], jobs: int, done: Callable[[str, str], None]) -> None:
    # The runs release the GIL, each on a single-threaded pool of its own: threads suffice.
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(_run_task, task): run_id for run_id, task in todo}
        for f in as_completed(futures):
            done(futures[f], f.result())


def _dask(
    client: Any, sweep_id: str, todo: list[tuple[str, str]], done: Callable[[str, str], None]
) -> None:
    from distributed import as_completed as dask_completed

    if not todo:
        return
    keys = [f"gvcover-run-{sweep_id}-{run_id}" for run_id, _ in todo]
    futures = client.map(_run_task, [task for _, task in todo], key=keys, pure=False)
    ids = {f.key: run_id for f, (run_id, _) in zip(futures, todo)}
    for f in dask_completed(futures):
        done(ids[f.key], f.result())


def sweep(
    path_or_dict: str | os.PathLike[str] | dict[str, Any],
    client: Any = None,
    out: str | os.PathLike[str] | None = None,
    *,
    jobs: int | None = None,
    progress: bool | None = None,
) -> list[dict[str, Any]]:
    """Runs every run of a sweep; its rows, as ``results.jsonl`` has them, without ``wall_time_s``.

    ``path_or_dict`` is a sweep file (docs/studies.md), or a dict of its fields whose ``base`` is
    relative to the current directory. Every run is validated before any starts (``SweepError``
    with the message of ``gvcover sweep``).

    With ``client`` (a ``dask.distributed.Client``) the runs are mapped over the cluster's
    workers, one task per run; Dask reschedules the runs of a worker that dies. Without one they
    run here, ``jobs`` at a time (default: one per core), each single-threaded.

    With ``out``, the directory is that of ``gvcover sweep FILE --out OUT``: each finished run is
    appended to ``results.jsonl`` (flushed) as it arrives, runs already there are not made again
    (so an interrupted call, or a sweep the command began, is resumed), and at the end
    ``results.jsonl`` and ``results.csv`` are rewritten in sweep order.

    Rows are in sweep order. A run that fails has its message in ``error`` (and a warning names
    it); the others are unaffected. ``progress`` (default: when stderr is a terminal) prints the
    count and an ETA on stderr.
    """
    # Checked before anything is read or written (out= creates its directory).
    n = jobs if jobs is not None else (os.cpu_count() or 1)
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ValueError(f"jobs: must be a whole number of at least 1, got {jobs!r}")
    plan = _plan(path_or_dict)
    tasks: list[tuple[str, str]] = plan.tasks()
    recorder = plan.recorder(os.fspath(out)) if out is not None else None
    todo = [(run_id, task) for run_id, task in tasks if recorder is None or not recorder.has(run_id)]
    show = sys.stderr.isatty() if progress is None else bool(progress)
    report = _Progress(plan.name, len(tasks), len(tasks) - len(todo), show)
    lines: dict[str, str] = {}

    def done(run_id: str, line: str) -> None:
        if recorder is not None:
            recorder.record(line)
        lines[run_id] = line
        report(json.loads(line))

    if client is None:
        _local(todo, n, done)
    else:
        _dask(client, plan.sweep_id, todo, done)

    if recorder is not None:
        ordered, missing = recorder.finish()
        if missing:
            raise RuntimeError(f"{len(missing)} runs have no result: {', '.join(missing[:5])}")
    else:
        ordered = [lines[run_id] for run_id, _ in tasks]
    rows = [_timeless(json.loads(line)) for line in ordered]
    failed = [r["run_id"] for r in rows if r.get("error") is not None]
    if failed:
        warnings.warn(
            f"sweep {plan.name}: {len(failed)} of {len(rows)} runs failed "
            f"({', '.join(failed[:5])}{', …' if len(failed) > 5 else ''}); "
            "their rows hold the error",
            RuntimeWarning,
            stacklevel=2,
        )
    return rows


def _timeless(row: dict[str, Any]) -> dict[str, Any]:
    row.pop("wall_time_s", None)
    return row
