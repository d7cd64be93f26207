"""Fixtures of the gvcover Python tests: the repository's scenarios and the `gvcover` command."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
SCENARIOS = REPO / "scenarios"
CASE_5_2_1 = SCENARIOS / "paper" / "5.2-case1-square.toml"


def shipped_scenarios() -> list[Path]:
    """Every scenario file the repository ships (scenarios/studies/ holds sweep files, which
    are not scenarios)."""
    studies = SCENARIOS / "studies"
    return sorted(p for p in SCENARIOS.rglob("*.toml") if studies not in p.parents)


def reads_other_files(path: Path) -> bool:
    """Whether the scenario names files beside it (a GeoJSON area, an agents CSV), which a
    scenario made from text alone cannot find."""
    text = path.read_text()
    return "geojson =" in text or "agents_csv =" in text


def gvcover_command() -> Path:
    """The `gvcover` binary: $GVCOVER_BIN, else the workspace's release or debug build."""
    env = os.environ.get("GVCOVER_BIN")
    if env:
        path = Path(env)
        if not path.is_file():
            pytest.fail(f"GVCOVER_BIN={env} is not a file")
        return path
    for profile in ("release", "debug"):
        path = REPO / "target" / profile / "gvcover"
        if path.is_file():
            return path
    found = shutil.which("gvcover")
    if found:
        return Path(found)
    pytest.fail(
        "no gvcover binary: build it (cargo build --release -p gvcover-runner) or set GVCOVER_BIN"
    )


@pytest.fixture(scope="session")
def gvcover_bin() -> Path:
    return gvcover_command()


def run_command(binary: Path, *args: str | Path, check: bool = True) -> subprocess.CompletedProcess:
    """Runs `gvcover ARGS` from the repository root and returns the finished process."""
    process = subprocess.run(
        [str(binary), *map(str, args)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    if check and process.returncode != 0:
        pytest.fail(f"gvcover {' '.join(map(str, args))} failed: {process.stderr}")
    return process
