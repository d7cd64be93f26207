"""The live explorer (`gvcover serve`) in headless Chromium, and its HTTP API."""

import json
import re
import signal
import subprocess
import urllib.error
import urllib.request

import pytest

from conftest import ROOT

SCENARIO = ROOT / "scenarios/paper/5.2-case1-square.toml"


@pytest.fixture()
def server(gvcover):
    proc = subprocess.Popen([str(gvcover), "serve", str(SCENARIO)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        m = re.match(r"gvcover serve: (http://127\.0\.0\.1:\d+/) ", line)
        assert m, line
        yield proc, m.group(1)
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()


def post(url, body: bytes):
    req = urllib.request.Request(url, data=body, method="POST", headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


def eval_json(gvcover, tmp_path, agents):
    """`gvcover eval --json` of the scenario file with its agents replaced by `agents`."""
    text = SCENARIO.read_text()
    head = text[: text.index("[[agents]]")]
    blocks = []
    for a in agents:
        p = a["position"]
        blocks.append(
            f"[[agents]]\nposition = [{p[0]!r}, {p[1]!r}, {p[2]!r}]\npan_deg = {a['pan_deg']!r}\n"
            f"tilt_deg = {a['tilt_deg']!r}\nhalf_fov_deg = {a['half_fov_deg']!r}\n"
        )
    path = tmp_path / "moved.toml"
    path.write_text(head + "\n".join(blocks))
    r = subprocess.run([str(gvcover), "eval", "--json", str(path)], capture_output=True, text=True, timeout=120)
    return r.returncode, r.stdout, r.stderr


def test_drag_changes_h_to_what_eval_gives(server, page, gvcover, tmp_path):
    proc, url = server
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    page.wait_for_function("window.gvcoverReplay && window.gvcoverReplay.ready === true", timeout=60_000)
    h0 = page.evaluate("window.gvcoverReplay.report.H")
    before = page.evaluate("window.gvcoverReplay.agents()")
    n0 = page.evaluate("window.gvcoverReplay.evaluations")
    # Drag agent 1 (overlapping agent 0 at the start) by 60 px to the right and 40 px up.
    u, v = page.evaluate(f"window.gvcoverReplay.toCanvas({before[1]['x']}, {before[1]['y']})")
    box = page.locator("#view").bounding_box()
    x, y = box["x"] + 1 + u, box["y"] + 1 + v
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 30, y - 20, steps=3)
    page.mouse.move(x + 60, y - 40, steps=3)
    page.mouse.up()
    page.wait_for_function(f"window.gvcoverReplay.evaluations > {n0}", timeout=60_000)
    after = page.evaluate("window.gvcoverReplay.agents()")
    m_per_px = 1.0 / (page.evaluate("window.gvcoverReplay.toCanvas(1, 0)[0] - window.gvcoverReplay.toCanvas(0, 0)[0]"))
    assert after[1]["x"] - before[1]["x"] == pytest.approx(60 * m_per_px, abs=1.5 * m_per_px)
    assert after[1]["y"] - before[1]["y"] == pytest.approx(40 * m_per_px, abs=1.5 * m_per_px)
    assert after[:1] + after[2:] == before[:1] + before[2:]
    h1 = page.evaluate("window.gvcoverReplay.report.H")
    assert abs(h1 - h0) > 1e-4 * h0
    state = [{"position": [a["x"], a["y"], a["z"]], "pan_deg": a["pan_deg"], "tilt_deg": a["tilt_deg"],
              "half_fov_deg": a["half_fov_deg"]} for a in after]
    code, out, err = eval_json(gvcover, tmp_path, state)
    assert code == 0, err
    assert json.loads(out)["H"] == pytest.approx(h1, rel=1e-9)
    assert errors == []


def test_bad_requests_get_400_and_the_next_good_one_works(server, gvcover, tmp_path):
    proc, url = server
    with urllib.request.urlopen(url + "scenario", timeout=60) as r:
        scenario = json.loads(r.read())
    agents = scenario["agents"]
    assert len(agents) == 6 and set(agents[0]) == {"position", "pan_deg", "tilt_deg", "half_fov_deg"}
    code, body = post(url + "evaluate", b'{"agents": [')
    assert code == 400 and json.loads(body)["error"].startswith("malformed JSON")
    code, body = post(url + "evaluate", json.dumps({"agents": agents[:5]}).encode())
    assert code == 400 and "expected 6 agents" in json.loads(body)["error"]
    # Out of limits: the command's own message for the same state in a file.
    bad = json.loads(json.dumps(agents))
    bad[2]["tilt_deg"] = 80.0
    code, body = post(url + "evaluate", json.dumps({"agents": bad}).encode())
    assert code == 400
    ecode, _, eerr = eval_json(gvcover, tmp_path, bad)
    assert ecode == 2
    message = json.loads(body)["error"]
    assert "agents[2].tilt_deg = 80" in message
    assert message in re.sub(r"\S+moved\.toml:\d+:\d+: ", "", eerr), (message, eerr)
    code, body = post(url + "evaluate", b"x" * (8 * 1024 * 1024 + 1))
    assert code == 400 and "8 MiB" in json.loads(body)["error"]
    # The next good request works, and is exactly what `gvcover eval --json` prints.
    code, body = post(url + "evaluate", json.dumps({"agents": agents}).encode())
    assert code == 200
    ecode, eout, _ = eval_json(gvcover, tmp_path, agents)
    assert ecode == 0
    assert body == eout
    # One step of the law moves the agents.
    code, body = post(url + "step", json.dumps({"agents": agents}).encode())
    assert code == 200
    stepped = json.loads(body)["agents"]
    assert len(stepped) == 6 and stepped != agents
    # Ctrl-C stops the server cleanly.
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=10) == 0
    assert "stopped" in proc.stderr.read()
