"""The replay page of the Section 5.2 case 1 run, opened from disk in headless Chromium."""

import io
import json
import math

from PIL import Image

from conftest import read_csv

# gvcover-plot's agent colours (crates/plot/src/palette.rs) and its neutral colours.
AGENTS = [
    (0x00, 0x72, 0xB2), (0xE6, 0x9F, 0x00), (0x00, 0x9E, 0x73), (0xD5, 0x5E, 0x00),
    (0x56, 0xB4, 0xE9), (0xCC, 0x79, 0xA7), (0xF0, 0xE4, 0x42), (0x33, 0x22, 0x88),
    (0x88, 0x22, 0x55), (0x11, 0x77, 0x33), (0x99, 0x99, 0x33), (0x66, 0x11, 0x00),
]
NEUTRAL = (255, 255, 255)
OUTSIDE = (0xD9, 0xD9, 0xD9)


def fill(i):
    return tuple(round(0.4 * v + 0.6 * 255) for v in AGENTS[i % len(AGENTS)])


def close(a, b, tol=3):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def open_replay(page, run):
    errors, requests = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    url = (run / "replay.html").as_uri()
    page.goto(url)
    page.wait_for_function("window.gvcoverReplay && window.gvcoverReplay.frames > 0")
    return url, errors, requests


def test_loads_with_no_console_error_and_no_request(page, case1_run):
    url, errors, requests = open_replay(page, case1_run)
    page.evaluate("window.gvcoverReplay.seek(window.gvcoverReplay.frames - 1)")
    page.wait_for_timeout(300)
    assert errors == []
    # The only request is the page itself, read from disk.
    assert requests == [url]


def test_frames_times_agents_and_metrics_equal_the_csv_rows(page, case1_run):
    open_replay(page, case1_run)
    trajectory = read_csv(case1_run / "trajectory.csv")
    series = read_csv(case1_run / "timeseries.csv")
    summary = json.loads((case1_run / "summary.json").read_text())
    by_time = {}
    for row in trajectory:
        by_time.setdefault(float(row["t"]), []).append(row)
    times = sorted(by_time)
    frames = page.evaluate("window.gvcoverReplay.frames")
    assert summary["steps"] == 750
    # The 750-step run fits the budget: every step is a frame.
    assert frames == len(times) == 751
    assert page.evaluate("window.gvcoverReplay.times") == times
    fields = ["x", "y", "z", "pan_deg", "tilt_deg", "half_fov_deg"]
    for i in [0, 1, 137, 375, 749, 750]:
        agents = page.evaluate(f"window.gvcoverReplay.agents({i})")
        rows = by_time[times[i]]
        assert len(agents) == len(rows) == 6
        for a, row in zip(agents, rows):
            assert a == {f: float(row[f]) for f in fields}, (i, row)
        m = page.evaluate(f"window.gvcoverReplay.metrics({i})")
        r = series[i]
        assert m == {"t": float(r["t"]), "H": float(r["H"]), "coverage": float(r["coverage"]),
                     "quality_ratio": float(r["quality_ratio"])}
    assert page.evaluate("window.gvcoverReplay.metrics(750).H") == summary["H"]


def test_play_advances_the_frame(page, case1_run):
    open_replay(page, case1_run)
    page.evaluate("window.gvcoverReplay.seek(0)")
    assert page.evaluate("window.gvcoverReplay.current") == 0
    page.click("#play")
    page.wait_for_function("window.gvcoverReplay.current >= 5", timeout=10_000)
    page.click("#play")  # pause
    stopped = page.evaluate("window.gvcoverReplay.current")
    page.wait_for_timeout(400)
    assert page.evaluate("window.gvcoverReplay.current") == stopped
    assert page.input_value("#slider") == str(stopped)


def inside(ring, p):
    """Even-odd point in ring."""
    x, y = p
    c = False
    for k in range(len(ring)):
        (x1, y1), (x2, y2) = ring[k], ring[k - 1]
        if (y1 > y) != (y2 > y) and x < (x2 - x1) * (y - y1) / (y2 - y1) + x1:
            c = not c
    return c


def seg_dist(p, a, b):
    (px, py), (ax, ay), (bx, by) = p, a, b
    dx, dy = bx - ax, by - ay
    L = dx * dx + dy * dy
    s = 0 if L == 0 else max(0, min(1, ((px - ax) * dx + (py - ay) * dy) / L))
    return math.hypot(ax + s * dx - px, ay + s * dy - py)


def test_screenshot_shows_region_cells_and_footprints(page, case1_run):
    """Pixels at known places of the last frame: the final.json document is its evaluation."""
    open_replay(page, case1_run)
    last = page.evaluate("window.gvcoverReplay.frames - 1")
    page.evaluate(f"window.gvcoverReplay.seek({last})")
    shot = Image.open(io.BytesIO(page.locator("#view").screenshot())).convert("RGB")
    # The element's screenshot includes its 1 px border.
    to_px = lambda x, y: [c + 1 for c in page.evaluate(f"window.gvcoverReplay.toCanvas({x}, {y})")]
    final = json.loads((case1_run / "final.json").read_text())
    agents = page.evaluate(f"window.gvcoverReplay.agents({last})")
    # Every line drawn: rings of every agent, in metres; markers and labels are kept clear of.
    rings = []
    for a in final["agents"]:
        rings += [a["footprint"], a["guaranteed_footprint"]] + [r for poly in a["cell"] for r in poly]
    m_per_px = 1.0 / (to_px(1.0, 0.0)[0] - to_px(0.0, 0.0)[0])

    def clear(p):
        if any(math.hypot(p[0] - a["x"], p[1] - a["y"]) < 40 * m_per_px for a in agents):
            return False
        return all(seg_dist(p, r[k], r[k - 1]) > 6 * m_per_px for r in rings if r for k in range(len(r)))

    # Outside the region (the margin), clear of every line, is grey; the outline at x = 0 black.
    margin = [p for p in [(-0.08, y / 10) for y in range(60)] + [(6.08, y / 10) for y in range(60)] if clear(p)]
    assert margin
    for p in margin[:5]:
        u, v = to_px(*p)
        assert close(shot.getpixel((round(u), round(v))), OUTSIDE), p
    u, v = to_px(0.0, margin[0][1]) if margin[0][0] < 0 else to_px(6.0, margin[0][1])
    assert max(shot.getpixel((round(u), round(v)))) < 80
    checked = 0
    for i, a in enumerate(final["agents"]):
        poly = max(a["cell"], key=lambda p: abs(sum(x1 * y2 - x2 * y1 for (x1, y1), (x2, y2) in zip(p[0], p[0][1:]))), default=None)
        if poly is None:
            continue
        xs, ys = [q[0] for q in poly[0]], [q[1] for q in poly[0]]
        found = None
        for gx in range(1, 20):
            for gy in range(1, 20):
                p = (min(xs) + gx / 20 * (max(xs) - min(xs)), min(ys) + gy / 20 * (max(ys) - min(ys)))
                if inside(poly[0], p) and not any(inside(h, p) for h in poly[1:]) and clear(p):
                    found = p
                    break
            if found:
                break
        if found is None:
            continue
        u, v = to_px(*found)
        got = shot.getpixel((round(u), round(v)))
        assert close(got, fill(i)), (i, found, got, fill(i))
        checked += 1
    assert checked >= 4, checked
    # The neutral zone: a point in no guaranteed footprint, far from everything, is white.
    neutral = None
    for gx in range(1, 30):
        for gy in range(1, 30):
            p = (6.0 * gx / 30, 6.0 * gy / 30)
            if not any(inside(a["guaranteed_footprint"], p) for a in final["agents"]) and clear(p):
                neutral = p
                break
        if neutral:
            break
    assert neutral is not None
    u, v = to_px(*neutral)
    assert close(shot.getpixel((round(u), round(v))), NEUTRAL)
    # A marker's centre is its agent's colour.
    u, v = to_px(agents[3]["x"], agents[3]["y"])
    assert close(shot.getpixel((round(u), round(v))), AGENTS[3], tol=8)
