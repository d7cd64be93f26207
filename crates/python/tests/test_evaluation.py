"""Evaluations: the same numbers as `gvcover eval --json`, numpy arrays, geometry, pickling."""

from __future__ import annotations

import json
import pickle
import subprocess
import sys

import numpy as np
import pytest
import shapely
from shapely.geometry import shape

import gvcover
from conftest import CASE_5_2_1, SCENARIOS, run_command, shipped_scenarios

DISKS = SCENARIOS / "gv-square.toml"


@pytest.mark.parametrize("path", shipped_scenarios(), ids=lambda p: p.name)
def test_to_json_is_the_commands_output_byte_for_byte(path, gvcover_bin):
    ev = gvcover.Scenario.load(path).evaluate()
    printed = run_command(gvcover_bin, "eval", "--json", path).stdout
    assert ev.to_json() + "\n" == printed


@pytest.mark.parametrize("path", [CASE_5_2_1, DISKS], ids=lambda p: p.name)
def test_numbers_and_arrays_are_the_reports(path):
    sc = gvcover.Scenario.load(path)
    ev = sc.evaluate()
    report = json.loads(ev.to_json())
    assert ev.H == report["H"]
    assert ev.coverage == report["coverage"]
    assert ev.quality_ratio == report["quality_ratio"]
    assert ev.region_measure == report["region_measure"]
    assert ev.region_area == report["region_area"]
    assert ev.neutral_measure == report["neutral_measure"]
    assert ev.n_agents == sc.n_agents == len(report["agents"])
    for name in ("cell_measure", "covered_measure", "quality"):
        values = getattr(ev, name)
        assert isinstance(values, np.ndarray)
        assert values.dtype == np.float64 and values.shape == (sc.n_agents,)
    assert ev.cell_measure.tolist() == [a["cell_measure"] for a in report["agents"]]
    assert ev.covered_measure.tolist() == [a["covered_measure"] for a in report["agents"]]
    if sc.sensor == "disk":
        assert np.isnan(ev.quality).all()
    else:
        assert ev.quality.tolist() == [a["quality"] for a in report["agents"]]
    assert np.array_equal(ev.state, sc.state)


@pytest.mark.parametrize("path", [CASE_5_2_1, DISKS], ids=lambda p: p.name)
def test_cells_and_footprints_read_in_shapely(path):
    sc = gvcover.Scenario.load(path)
    ev = sc.evaluate()
    report = json.loads(ev.to_json())
    cells = [shape(c) for c in ev.cells]
    assert len(cells) == sc.n_agents
    region = shapely.box(0, 0, 6, 6)
    for cell, a in zip(cells, report["agents"]):
        assert cell.geom_type == "MultiPolygon"
        assert cell.is_valid
        # A uniform density of 1: the cell's measure is its area (flattened arcs, so to 1e-6).
        assert cell.area == pytest.approx(a["cell_measure"], rel=1e-6, abs=1e-9)
        assert region.buffer(1e-9).contains(cell)
    union = shapely.union_all(cells)
    assert union.area == pytest.approx(sum(c.area for c in cells), rel=1e-9)  # disjoint
    for g, a in zip(ev.guaranteed_footprints, report["agents"]):
        poly = shape(g)
        assert poly.geom_type == "Polygon"
        ring = a["guaranteed_footprint"]
        assert g.is_empty == (len(ring) == 0)
        if ring:
            assert list(poly.exterior.coords)[:-1] == [tuple(p) for p in ring]
            assert poly.is_valid and poly.area > 0
    for g, a in zip(ev.footprints, report["agents"]):
        assert [list(p) for p in shape(g).exterior.coords[:-1]] == a["footprint"]


def test_ties_are_the_reports():
    ev = gvcover.Scenario.load(CASE_5_2_1).evaluate()
    report = json.loads(ev.to_json())
    assert ev.ties == report["ties"]


@pytest.mark.parametrize("path", [CASE_5_2_1, DISKS], ids=lambda p: p.name)
def test_evaluation_pickles_to_the_same_numbers(path):
    ev = gvcover.Scenario.load(path).evaluate()
    back = pickle.loads(pickle.dumps(ev))
    assert back.to_json() == ev.to_json()
    assert np.array_equal(back.cell_measure, ev.cell_measure)


def test_pickles_load_in_a_fresh_process(tmp_path):
    sc = gvcover.Scenario.load(CASE_5_2_1)
    sim = gvcover.Simulation(sc)
    res = sim.run(duration=0.4)
    blob = tmp_path / "objects.pickle"
    blob.write_bytes(pickle.dumps((sc, sc.evaluate(), res)))
    code = (
        "import pickle, sys\n"
        "sc, ev, res = pickle.loads(open(sys.argv[1], 'rb').read())\n"
        "print(ev.to_json() == sc.evaluate().to_json(), res.steps, ev.H)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(blob)], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == ["True", "2", repr(sc.evaluate().H)]


def test_geometry_objects_are_plain_geojson():
    ev = gvcover.Scenario.load(DISKS).evaluate()
    cell = ev.cells[0]
    gi = cell.__geo_interface__
    assert gi["type"] == "MultiPolygon" == cell.type
    ring = gi["coordinates"][0][0]
    assert ring[0] == ring[-1]
    assert pickle.loads(pickle.dumps(cell)) == cell
    with pytest.raises(ValueError):
        gvcover.Geometry({"type": "Point", "coordinates": [0, 0]})
