//! The replay page, the figures and the explorer's API, without a browser (the browser tests are
//! in `tests/browser/`).

use std::path::Path;
use std::process::Command;

use crate::common::{run_to, scratch};
use gvcover_runner::replay::Ends;
use gvcover_runner::replay::{FRAME_BUDGET_BYTES, replay_html};
use gvcover_runner::{Explorer, RunData, Scenario, eval_json, write_views};
use serde_json::Value;

fn scenario(file: &str, duration: Option<f64>) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/scenarios")
        .join(file);
    let mut text = std::fs::read_to_string(&path).unwrap();
    if let Some(d) = duration {
        text = text.replace("duration = 150.0", &format!("duration = {d}"));
    }
    Scenario::parse(&text, &path).unwrap()
}

/// The data object written into a replay page.
fn page_data(html: &str) -> Value {
    let start = html.find("const DATA = ").unwrap() + "const DATA = ".len();
    let end = start + html[start..].find(";\n(function").unwrap();
    serde_json::from_str(&html[start..end].replace("<\\/", "</")).unwrap()
}

/// The same numbers, up to serde_json's parsing, which is not correctly rounded without its
/// `float_roundtrip` feature (the browser test compares them exactly, as JavaScript parses them).
fn same(got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        approx::assert_relative_eq!(*g, *w, max_relative = 1e-15);
    }
}

#[test]
fn replay_frames_are_the_csv_rows_and_every_step_within_the_budget() {
    let dir = scratch("replay-rows");
    run_to(&scenario("paper/5.2-case1-square.toml", Some(20.0)), &dir);
    let views = write_views(&dir, Some(&dir.join("replay.html")), None).unwrap();
    let info = views.replay.unwrap();
    assert_eq!((info.frames, info.steps), (101, 101));
    let html = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert_eq!(info.bytes, html.len());
    // Self-contained: nothing a browser would load (the browser test watches the requests).
    for needle in ["src=", "http://", "https://", "@import", "stylesheet"] {
        assert!(!html.contains(needle), "the page names {needle}");
    }
    let data = page_data(&html);
    let trajectory = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let rows: Vec<Vec<f64>> = trajectory
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let series: Vec<Vec<f64>> = series
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let frames = data["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 101);
    for k in [0usize, 1, 50, 100] {
        same(&[data["times"][k].as_f64().unwrap()], &[rows[6 * k][0]]);
        for i in 0..6 {
            let got: Vec<f64> = frames[k]["agents"][i]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            same(&got, &rows[6 * k + i][2..8]);
        }
        let m: Vec<f64> = data["metrics"][k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        same(&m, &series[k]);
        // Every agent has its rings: the nominal footprint at least a triangle.
        assert_eq!(frames[k]["fp"].as_array().unwrap().len(), 6);
        for ring in frames[k]["fp"].as_array().unwrap() {
            assert!(ring.as_array().unwrap().len() >= 6);
        }
    }
}

#[test]
fn the_paper_run_keeps_every_step_in_at_most_5_mb() {
    let dir = scratch("replay-budget");
    run_to(&scenario("paper/5.2-case1-square.toml", Some(150.0)), &dir);
    let run = RunData::read(&dir).unwrap();
    let ends = Ends::of(&run).unwrap();
    let (html, info) = replay_html(&run, &ends).unwrap();
    // The paper run: every one of its 751 steps, in at most 5 MB.
    assert_eq!((info.frames, info.steps), (751, 751));
    assert!(html.len() <= 5_000_000, "{} bytes", html.len());
    assert!(html.len() >= FRAME_BUDGET_BYTES / 4, "{} bytes", html.len());
}

/// The views evaluate to draw: they keep none of the cells a gradient reads (at 10,000 disk
/// agents those were most of `gvcover run`'s peak memory), and their reports are `evaluate()`'s
/// bit for bit, so the page and the figures are the same.
#[test]
fn the_views_keep_no_gradient_cells_and_report_what_evaluate_reports() {
    let dir = scratch("views-lean");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenarios/gv-square.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("duration = 60.0", "duration = 1.0");
    run_to(&Scenario::parse(&text, &path).unwrap(), &dir);
    let run = RunData::read(&dir).unwrap();
    let ends = Ends::of(&run).unwrap();
    let last = run.series.len() - 1;
    for (lean, k) in [(&ends.start, 0), (&ends.end, last)] {
        let full = gvcover_runner::evaluate(&run.scenario_at(k)).unwrap();
        assert!(!full.covered_cells.is_empty() && !full.gv_cells.is_empty());
        assert!(lean.covered_cells.is_empty() && lean.gv_cells.is_empty());
        let drawn = gvcover_partition::Evaluation {
            gv_cells: Vec::new(),
            covered_cells: Vec::new(),
            ..full
        };
        assert_eq!(format!("{lean:?}"), format!("{drawn:?}"), "step {k}");
    }
}

/// A shipped scenario shortened to `duration` seconds.
fn shortened(file: &str, duration: f64) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/scenarios")
        .join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let text: Vec<String> = text
        .lines()
        .map(|l| match l.trim() {
            t if t.starts_with("duration = ") => format!("duration = {duration}"),
            _ => l.to_string(),
        })
        .collect();
    Scenario::parse(&text.join("\n"), &path).unwrap()
}

/// `trajectory.csv`'s rows, every column a number (`None` where empty).
fn trajectory_rows(dir: &Path) -> Vec<Vec<Option<f64>>> {
    std::fs::read_to_string(dir.join("trajectory.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().ok()).collect())
        .collect()
}

/// The run read back holds every row of `trajectory.csv` at its step and agent, PTZ cameras'
/// six numbers and disks' two, and nothing beyond: the replay and the figures read the states
/// from one array now, not from a vector per row.
#[test]
fn a_run_read_back_holds_every_row_of_its_trajectory() {
    for (file, width) in [("paper/5.2-case1-square.toml", 6), ("gv-square.toml", 2)] {
        let dir = scratch("trajectory-rows");
        run_to(&shortened(file, 1.0), &dir);
        let run = RunData::read(&dir).unwrap();
        let t = &run.trajectory;
        let n = t.agents();
        assert_eq!(n, run.scenario.swarm().len(), "{file}");
        let rows = trajectory_rows(&dir);
        assert_eq!(t.steps() * n, rows.len(), "{file}");
        assert_eq!((t.steps(), t.times().len()), (run.series.len(), t.steps()));
        for (r, row) in rows.iter().enumerate() {
            let (k, i) = (r / n, r % n);
            assert_eq!(t.time(k), row[0], "{file}: row {r}");
            assert_eq!(row[1], Some(i as f64));
            let want: Vec<f64> = row[2..2 + width].iter().map(|v| v.unwrap()).collect();
            assert_eq!(t.state(k, i), Some(&want[..]), "{file}: row {r}");
            assert!(row[2 + width..].iter().all(Option::is_none));
        }
        assert_eq!(t.step(0).unwrap().len(), n);
        assert_eq!(t.time(t.steps()), None);
        assert!(t.step(t.steps()).is_none());
        assert!(t.state(0, n).is_none() && t.state(t.steps(), 0).is_none());
    }
}

/// What `RunData::read` says of a `trajectory.csv` that `gvcover run` did not write: the file,
/// the line and the problem, as when the whole file was read at once.
#[test]
fn a_broken_trajectory_names_its_line() {
    let dir = scratch("trajectory-broken");
    run_to(&shortened("gv-square.toml", 0.2), &dir);
    let good = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let path = dir.join("trajectory.csv");
    let error = |text: &str| {
        std::fs::write(&path, text).unwrap();
        RunData::read(&dir).map(|_| ()).unwrap_err().to_string()
    };
    let p = path.display();
    let with = |k: usize, row: &str| {
        let mut l = lines.clone();
        l[k] = row;
        l.join("\n") + "\n"
    };
    assert_eq!(
        error(&with(3, "0,2,1,2,,,")),
        format!("{p}:4: expected at least 8 columns, found 7")
    );
    assert_eq!(
        error(&with(3, "0,x2,1,2,,,,")),
        format!("{p}:4: agent = \"x2\" is not an index")
    );
    assert_eq!(
        error(&with(3, "0,2,nan,2,,,,")),
        format!("{p}:4: x = \"nan\" is not a finite number")
    );
    assert_eq!(
        error(&with(3, "0,3,1,2,,,,")),
        format!("{p}:4: expected agent 2 at t = 0, found agent 3 at t = 0")
    );
    assert_eq!(
        error(&lines[..lines.len() - 1].join("\n")),
        format!("{p}:1: expected whole steps of 6 agents")
    );
    assert_eq!(
        error("t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg\n"),
        format!("{p}:1: expected whole steps of 6 agents")
    );
    // A blank line is a row too; CRLF and a missing last newline read as the file written.
    assert_eq!(
        error(&format!("{good}\n")),
        format!(
            "{p}:{}: expected at least 8 columns, found 1",
            lines.len() + 1
        )
    );
    for same in [good.replace('\n', "\r\n"), good.trim_end().to_string()] {
        std::fs::write(&path, same).unwrap();
        let run = RunData::read(&dir).unwrap();
        assert_eq!(run.trajectory.steps() * 6, lines.len() - 1);
    }
    std::fs::remove_file(&path).unwrap();
    let e = RunData::read(&dir).map(|_| ()).unwrap_err().to_string();
    assert_eq!(
        e,
        format!("{p}: cannot read (is this a directory written by `gvcover run`?)")
    );
}

#[test]
fn run_writes_replay_and_figures_unless_told_not_to_and_replay_needs_a_run() {
    let dir = scratch("views-cli");
    let gv = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenarios/gv-square.toml");
    let gvcover = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_gvcover"))
            .args(args)
            .output()
            .unwrap()
    };
    let d = dir.join("a");
    let out = gvcover(&["run", gv.to_str().unwrap(), "--out", d.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(d.join("replay.html").is_file());
    for f in [
        "partition.png",
        "paths.png",
        "coverage.png",
        "h.png",
        "3d.png",
    ] {
        let bytes = std::fs::read(d.join("figures").join(f)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{f}");
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("replay: ") && stderr.contains("figures: 5 files"),
        "{stderr}"
    );
    let e = dir.join("b");
    let out = gvcover(&[
        "run",
        gv.to_str().unwrap(),
        "--out",
        e.to_str().unwrap(),
        "--quiet",
        "--no-replay",
        "--no-figures",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stderr.is_empty());
    assert!(!e.join("replay.html").exists() && !e.join("figures").exists());
    // gvcover replay and gvcover plot make them afterwards, the same page as the run's.
    let page = dir.join("page.html");
    let out = gvcover(&["replay", e.to_str().unwrap(), "-o", page.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read(&page).unwrap(),
        std::fs::read(d.join("replay.html")).unwrap()
    );
    let out = gvcover(&["plot", e.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert!(e.join("figures/partition.png").is_file());
    // Not a run directory: invalid input, nothing written.
    let out = gvcover(&["replay", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("final.toml"));
    assert!(!dir.join("replay.html").exists());
}

fn explorer() -> (Explorer, Scenario) {
    let s = scenario("paper/5.2-case1-square.toml", None);
    (Explorer::new(s.clone()), s)
}

fn agents_of(explorer: &mut Explorer) -> Value {
    let a = explorer.handle("GET", "/scenario", b"");
    assert_eq!(a.status, 200);
    let v: Value = serde_json::from_str(&a.body).unwrap();
    v["agents"].clone()
}

#[test]
fn explorer_evaluates_exactly_as_eval_and_refuses_bad_requests() {
    let (mut ex, s) = explorer();
    let agents = agents_of(&mut ex);
    assert_eq!(agents.as_array().unwrap().len(), 6);
    assert_eq!(agents[0]["position"], serde_json::json!([0.6, 1.0, 0.5]));
    let body = serde_json::json!({ "agents": agents }).to_string();
    let a = ex.handle("POST", "/evaluate", body.as_bytes());
    assert_eq!(a.status, 200);
    assert_eq!(a.body, format!("{}\n", eval_json(&s).unwrap()));
    // Moved: the same as the scenario file with that agent moved.
    let mut moved = agents.clone();
    moved[1]["position"] = serde_json::json!([1.25, 2.0, 1.0]);
    let a = ex.handle(
        "POST",
        "/evaluate",
        serde_json::json!({ "agents": moved })
            .to_string()
            .as_bytes(),
    );
    assert_eq!(a.status, 200);
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/scenarios/paper/5.2-case1-square.toml");
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        "position = [0.5, 1.0, 0.5]",
        "position = [1.25, 2.0, 1.0]",
        1,
    );
    let file = Scenario::parse(&text, &path).unwrap();
    let want: Value = serde_json::from_str(&eval_json(&file).unwrap()).unwrap();
    let got: Value = serde_json::from_str(&a.body).unwrap();
    approx::assert_relative_eq!(
        got["H"].as_f64().unwrap(),
        want["H"].as_f64().unwrap(),
        max_relative = 1e-12
    );
    assert!((got["H"].as_f64().unwrap() - gvcover_runner::evaluate(&s).unwrap().h).abs() > 1e-3);
    // Bad requests: 400 with the command's messages, and the server state is unchanged.
    let bad = |body: &str| {
        let (mut ex, _) = explorer();
        let a = ex.handle("POST", "/evaluate", body.as_bytes());
        assert_eq!(a.status, 400, "{body}: {}", a.body);
        let v: Value = serde_json::from_str(&a.body).unwrap();
        v["error"].as_str().unwrap().to_owned()
    };
    assert!(bad("{\"agents\": [").starts_with("malformed JSON"));
    assert!(bad("[1, 2]").contains("JSON object"));
    assert!(bad("{\"agent\": []}").contains("unknown field"));
    let five = serde_json::json!({ "agents": agents.as_array().unwrap()[..5] }).to_string();
    assert_eq!(
        bad(&five),
        "agents: expected 6 agents (the scenario's), got 5"
    );
    let mut high = agents.clone();
    high[0]["position"] = serde_json::json!([0.6, 1.0, 5.0]);
    let message = bad(&serde_json::json!({ "agents": high }).to_string());
    let file_error = Scenario::parse(
        &text.replacen("[0.6, 1.0, 0.5]", "[0.6, 1.0, 5.0]", 1),
        &path,
    )
    .unwrap_err()
    .to_string();
    assert!(
        message.starts_with("agents[0].position[2] = 5"),
        "{message}"
    );
    assert!(file_error.ends_with(&message), "{file_error} / {message}");
    let mut typo = agents.clone();
    typo[0]["tilt"] = serde_json::json!(3.0);
    assert!(bad(&serde_json::json!({ "agents": typo }).to_string()).contains("tilt"));
    assert_eq!(gvcover_runner::serve::Explorer::too_large().status, 400);
    // Unknown routes and methods.
    let (mut ex, _) = explorer();
    assert_eq!(ex.handle("GET", "/nothing", b"").status, 404);
    assert_eq!(ex.handle("GET", "/evaluate", b"").status, 405);
    let page = ex.handle("GET", "/", b"");
    assert_eq!(
        (page.status, page.content_type),
        (200, "text/html; charset=utf-8")
    );
    assert!(page.body.contains("\"mode\":\"live\""));
}

#[test]
fn explorer_steps_the_law_and_a_scenario_without_control_cannot_step() {
    let (mut ex, s) = explorer();
    let a = ex.handle("POST", "/step", b"{}");
    assert_eq!(a.status, 200, "{}", a.body);
    let stepped: Value = serde_json::from_str(&a.body).unwrap();
    let before = agents_of(&mut Explorer::new(s));
    assert_eq!(stepped["agents"].as_array().unwrap().len(), 6);
    assert_ne!(stepped["agents"], before);
    // The explorer keeps the stepped state.
    assert_eq!(agents_of(&mut ex), stepped["agents"]);
    let no_control =
        Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/no-control.toml"))
            .unwrap();
    let a = Explorer::new(no_control).handle("POST", "/step", b"");
    assert_eq!(a.status, 400);
    assert!(a.body.contains("[control]"));
}
