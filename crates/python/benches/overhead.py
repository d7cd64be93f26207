"""The overhead of the Python package over the Rust code it calls (docs/performance.md).

Interleaves rounds of the same work done by the Rust example `python_overhead` (benches/) and
through the package, one rayon thread each, and prints the on-CPU time per operation:

- `sim.step()` on Section 5.2 case 1 and on 1,000 random PTZ agents, against
  `gvcover_runner::Simulation::step`;
- `sc.evaluate()` with its numpy arrays (cell_measure, covered_measure, quality) on 10,000 random
  disk agents, against `gvcover_runner::evaluate`.

    cargo build --release -p gvcover-benches --example python_overhead
    python crates/python/benches/overhead.py [ROUNDS]

On-CPU time (all threads of the process) leaves out the time spent waiting for a core, which
matters on a shared machine; the script prints the load average with every round.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import gvcover

REPO = Path(__file__).resolve().parents[3]
EXAMPLE = REPO / "target" / "release" / "examples" / "python_overhead"


def ptz_scenario(n: int, seed: int = 42) -> str:
    rng = np.random.default_rng(seed)
    side = float(np.sqrt(n) * 1.2)
    head = f"""name = "ptz-{n}"
[region]
outer = [[0, 0], [{side!r}, 0], [{side!r}, {side!r}], [0, {side!r}]]
[sensor]
kind = "ptz"
altitude_range = [0.3, 2.3]
tilt_max_deg = 30.0
half_fov_range_deg = [15.0, 35.0]
[uncertainty]
horizontal = 0.05
vertical = 0.05
[control]
law = "gradient"
dt = 0.2
duration = 150.0
[control.gains]
xy = 0.25
z = 0.25
pan = 0.0005
tilt = 0.0005
zoom = 0.0005
"""
    rows = []
    for _ in range(n):
        x, y = rng.uniform(0, side, 2).tolist()
        rows.append(
            f"[[agents]]\nposition = [{x!r}, {y!r}, {float(rng.uniform(0.5, 1.5))!r}]\n"
            f"pan_deg = {float(rng.uniform(-180, 180))!r}\ntilt_deg = {float(rng.uniform(-20, 20))!r}\n"
            f"half_fov_deg = {float(rng.uniform(16, 30))!r}\n"
        )
    return head + "".join(rows)


def disk_scenario(n: int, seed: int = 7) -> str:
    rng = np.random.default_rng(seed)
    side = float(np.sqrt(n))
    head = f"""name = "disk-{n}"
[region]
outer = [[0, 0], [{side!r}, 0], [{side!r}, {side!r}], [0, {side!r}]]
[sensor]
kind = "disk"
"""
    rows = [
        f"[[agents]]\nposition = [{x!r}, {y!r}]\nradius = 0.5\nuncertainty = {{ horizontal = 0.05 }}\n"
        for x, y in rng.uniform(0, side, (n, 2)).tolist()
    ]
    return head + "".join(rows)


def rust(path: Path, mode: str, n: int) -> float:
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    out = subprocess.run(
        [str(EXAMPLE), str(path), mode, str(n)], env=env, check=True, capture_output=True, text=True
    )
    return float(out.stdout)


def python(path: Path, mode: str, n: int) -> float:
    sc = gvcover.Scenario.load(path)
    if mode == "step":
        sim = gvcover.Simulation(sc)
        start = time.process_time()
        for _ in range(n):
            sim.step()
        return (time.process_time() - start) / n
    start = time.process_time()
    for _ in range(n):
        ev = sc.evaluate()
        ev.cell_measure, ev.covered_measure, ev.quality
    return (time.process_time() - start) / n


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    if not EXAMPLE.is_file():
        sys.exit(f"build the Rust side first: cargo build --release -p gvcover-benches --example python_overhead")
    gvcover.set_threads(1)
    tmp = Path(tempfile.mkdtemp())
    (tmp / "ptz1000.toml").write_text(ptz_scenario(1000))
    (tmp / "disk10000.toml").write_text(disk_scenario(10_000))
    workloads = [
        ("sim.step(), Section 5.2 case 1", REPO / "scenarios/paper/5.2-case1-square.toml", "step", 200),
        ("sim.step(), 1,000 PTZ agents", tmp / "ptz1000.toml", "step", 5),
        ("sc.evaluate() + arrays, 10,000 disks", tmp / "disk10000.toml", "eval", 3),
    ]
    for name, path, mode, n in workloads:
        r, p = [], []
        for k in range(rounds):
            r.append(rust(path, mode, n))
            p.append(python(path, mode, n))
            print(f"  {name} round {k}: rust {r[-1] * 1e3:.3f} ms, python {p[-1] * 1e3:.3f} ms, load {os.getloadavg()[0]:.1f}", flush=True)
        rm, pm = statistics.median(r), statistics.median(p)
        print(f"{name}: rust {rm * 1e3:.3f} ms, python {pm * 1e3:.3f} ms per op (medians of {rounds}), overhead {100 * (pm / rm - 1):+.1f} %", flush=True)


if __name__ == "__main__":
    main()
