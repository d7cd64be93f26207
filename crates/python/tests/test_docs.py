"""The README's Python example and every example of docs/python.md run as written."""

from __future__ import annotations

import contextlib
import io
import os
import re

import pytest

from conftest import REPO


def python_blocks(path):
    return re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S)


def run_blocks(blocks):
    namespace: dict = {}
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(REPO)
    try:
        with contextlib.redirect_stdout(out):
            for block in blocks:
                exec(compile(block, "<doc>", "exec"), namespace)
    finally:
        os.chdir(cwd)
    return out.getvalue()


def test_readme_python_example_runs():
    blocks = python_blocks(REPO / "README.md")
    assert len(blocks) == 1
    lines = run_blocks(blocks).splitlines()
    assert lines[0].startswith("planning-square ptz 6 H = ")
    assert lines[1:] == ["True", "(101, 6, 6)"]


def test_python_md_examples_run():
    blocks = python_blocks(REPO / "docs" / "python.md")
    assert len(blocks) >= 8
    out = run_blocks(blocks)
    assert "planning-square ptz 6" in out
    assert "4.0 True" in out
    assert "(6, 2) 0.5" in out
    assert "Polygon MultiPolygon" in out
    assert "region.outer" in out
    assert "['final.json', 'final.toml', 'summary.json', 'timeseries.csv', 'trajectory.csv']" in out
    assert "[(0.2, 1), (0.4, 2)]" in out
