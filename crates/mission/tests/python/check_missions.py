"""Checks of gvcover's geographic output against independent code (issue 16).

Run by .ci/run in the venv target/ci-venv (pyproj, pymavlink, shapely):

    target/ci-venv/bin/python crates/mission/tests/python/check_missions.py target/debug/gvcover

- pyproj: the local frame's positions (exported as lon/lat with their local x, y) against
  pyproj's WGS84 -> ECEF -> ENU, within 1 mm, and plane distances against pyproj.Geod geodesic
  distances within 1e-5 relative over 10 km, at 33.9 S, the equator, 47.4 N and 65 N;
- pymavlink: mavwp.MAVWPLoader loads every exported .waypoints file and its station comes back to
  the planned position within 1 cm;
- shapely: every polygon of coverage.geojson is valid, and its geodesic area (pyproj.Geod) matches
  the evaluation's measure within 0.1 %.
Prints "N passed, M failed" and exits non-zero on any failure.
"""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import shapely.geometry
from pymavlink import mavwp
from pyproj import Geod, Transformer

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "../../../.."))
GVCOVER = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target/debug/gvcover"))
GEOD = Geod(ellps="WGS84")
TO_ECEF = Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)

passed, failed = 0, 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAILED:", what)


def enu(lon, lat, lon0, lat0):
    """East and north (m) of a ground point in the tangent plane at (lon0, lat0), via pyproj."""
    x, y, z = TO_ECEF.transform(lon, lat, 0.0)
    x0, y0, z0 = TO_ECEF.transform(lon0, lat0, 0.0)
    dx, dy, dz = x - x0, y - y0, z - z0
    la, lo = math.radians(lat0), math.radians(lon0)
    e = -math.sin(lo) * dx + math.cos(lo) * dy
    n = -math.sin(la) * math.cos(lo) * dx - math.sin(la) * math.sin(lo) * dy + math.cos(la) * dz
    return e, n


def run(*args):
    out = subprocess.run([GVCOVER, *args], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"gvcover {' '.join(args)} failed ({out.returncode}): {out.stderr}")
    return out


def export(scenario, fmt, out):
    run("export", scenario, "--format", fmt, "--out", out, "--min-separation-m", "0")


def wide_scenario(directory, lon0, lat0):
    """A 20 km square around (lon0, lat0) in GeoJSON, agents up to 10 km from the origin."""
    dlat = 10_000.0 / 111_000.0
    dlon = dlat / math.cos(math.radians(lat0))
    ring = [[lon0 - dlon, lat0 - dlat], [lon0 + dlon, lat0 - dlat], [lon0 + dlon, lat0 + dlat],
            [lon0 - dlon, lat0 + dlat], [lon0 - dlon, lat0 - dlat]]
    geo = {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [ring]}}
    with open(os.path.join(directory, "wide.geojson"), "w") as f:
        json.dump(geo, f)
    agents = []
    for k in range(8):
        a = math.radians(45.0 * k + 10.0)
        r = 7_000.0 if k % 2 else 3_000.0
        agents.append(f"[[agents]]\nposition = [{r * math.cos(a):.3f}, {r * math.sin(a):.3f}, 100.0]\n"
                      "half_fov_deg = 20.0\n")
    toml = f"""name = "wide"
[region]
geojson = "wide.geojson"
origin_lonlat = [{lon0}, {lat0}]
[sensor]
kind = "ptz"
altitude_range = [30.0, 300.0]
tilt_max_deg = 30.0
half_fov_range_deg = [5.0, 30.0]
[uncertainty]
horizontal = 2.0
vertical = 3.0
""" + "\n".join(agents)
    path = os.path.join(directory, "wide.toml")
    with open(path, "w") as f:
        f.write(toml)
    return path


def positions(geojson_path):
    with open(geojson_path) as f:
        fc = json.load(f)
    pts = []
    for feat in fc["features"]:
        if feat["properties"]["kind"] == "position":
            lon, lat, alt = feat["geometry"]["coordinates"]
            pts.append((feat["properties"]["agent"], lon, lat, alt,
                        feat["properties"]["x_m"], feat["properties"]["y_m"]))
    return fc, sorted(pts)


def check_frames(tmp):
    for lon0, lat0 in [(151.2093, -33.8688), (-78.5, 0.0), (8.5417, 47.3769), (-18.1, 65.0)]:
        d = tempfile.mkdtemp(dir=tmp)
        scenario = wide_scenario(d, lon0, lat0)
        export(scenario, "geojson", os.path.join(d, "out"))
        _, pts = positions(os.path.join(d, "out", "coverage.geojson"))
        worst_mm, worst_rel = 0.0, 0.0
        for _, lon, lat, _, x, y in pts:
            e, n = enu(lon, lat, lon0, lat0)
            worst_mm = max(worst_mm, math.hypot(e - x, n - y) * 1e3)
        for i in range(len(pts)):
            for j in range(i + 1, len(pts)):
                _, lo1, la1, _, x1, y1 = pts[i]
                _, lo2, la2, _, x2, y2 = pts[j]
                _, _, s = GEOD.inv(lo1, la1, lo2, la2)
                worst_rel = max(worst_rel, abs(math.hypot(x1 - x2, y1 - y2) - s) / s)
            _, lo, la, _, x, y = pts[i]
            _, _, s = GEOD.inv(lon0, lat0, lo, la)
            worst_rel = max(worst_rel, abs(math.hypot(x, y) - s) / s)
        check(worst_mm < 1.0, f"({lon0}, {lat0}): position vs pyproj ENU {worst_mm:.4f} mm")
        check(worst_rel < 1e-5, f"({lon0}, {lat0}): distance vs geodesic {worst_rel:.2e}")
        print(f"frame at ({lon0}, {lat0}): {worst_mm:.2e} mm from pyproj, distances {worst_rel:.2e} relative")


def check_field(tmp):
    field = os.path.join(ROOT, "scenarios/missions/field.toml")
    out = os.path.join(tmp, "field")
    export(field, "geojson", out)
    export(field, "waypoints", out)
    fc, pts = positions(os.path.join(out, "coverage.geojson"))
    lon0, lat0 = fc["properties"]["origin_lonlat"]
    for agent, lon, lat, alt, x, y in pts:
        loader = mavwp.MAVWPLoader()
        n = loader.load(os.path.join(out, f"uav-{agent}.waypoints"))
        check(n == 6, f"uav {agent}: {n} items loaded")
        stations = [loader.wp(k) for k in range(loader.count()) if loader.wp(k).command == 16 and k > 0]
        w = stations[-1]
        e, nn = enu(w.y, w.x, lon0, lat0)
        err = math.hypot(e - x, nn - y)
        check(err < 0.01 and abs(w.z - alt) < 0.01, f"uav {agent}: waypoint {err:.4f} m from the plan")
    worst = 0.0
    for feat in fc["features"]:
        g = feat["geometry"]
        if g is None or g["type"] not in ("Polygon", "MultiPolygon"):
            continue
        shape = shapely.geometry.shape(g)
        check(shape.is_valid, f"{feat['properties']['kind']} {feat['properties']['agent']}: invalid polygon")
        area, _ = GEOD.geometry_area_perimeter(shape)
        measure = feat["properties"].get("measure", feat["properties"]["area_m2"])
        if measure > 1.0:
            rel = abs(abs(area) - measure) / measure
            worst = max(worst, rel)
            check(rel < 1e-3, f"{feat['properties']['kind']} {feat['properties']['agent']}: geodesic area "
                              f"{abs(area):.3f} m2 vs measure {measure:.3f}")
    print(f"field: geodesic areas within {worst:.2e} of the evaluation's measures")


def main():
    tmp = tempfile.mkdtemp(prefix="gvcover-missions-")
    try:
        check_frames(tmp)
        check_field(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
