"""Browser tests of the replay page and the live explorer, in Debian's headless Chromium.

Run by `.ci/run` (which installs chromium, Playwright and pytest into target/ci-venv) as

    GVCOVER_BIN=target/release/gvcover target/ci-venv/bin/python -m pytest crates/runner/tests/browser

Playwright drives /usr/bin/chromium through `executable_path`; `playwright install` is never run.
"""

import csv
import os
import pathlib
import subprocess

import pytest
from playwright.sync_api import sync_playwright

ROOT = pathlib.Path(__file__).resolve().parents[4]
CHROMIUM = os.environ.get("GVCOVER_CHROMIUM", "/usr/bin/chromium")
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def gvcover_bin() -> pathlib.Path:
    given = os.environ.get("GVCOVER_BIN")
    if given:
        return pathlib.Path(given).resolve()
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "gvcover"
        if p.exists():
            return p
    raise RuntimeError("no gvcover binary: build it or set GVCOVER_BIN")


@pytest.fixture(scope="session")
def gvcover():
    return gvcover_bin()


@pytest.fixture(scope="session")
def browser():
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


@pytest.fixture()
def page(browser):
    context = browser.new_context(viewport={"width": 1100, "height": 1000}, device_scale_factor=1)
    pg = context.new_page()
    yield pg
    context.close()


@pytest.fixture(scope="session")
def case1_run(gvcover, tmp_path_factory):
    """The Section 5.2 case 1 run (750 steps), with its replay."""
    out = tmp_path_factory.mktemp("case1") / "run"
    subprocess.run(
        [str(gvcover), "run", str(ROOT / "scenarios/paper/5.2-case1-square.toml"), "--out", str(out),
         "--quiet", "--no-figures"],
        check=True,
        timeout=600,
    )
    return out


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
