use std::path::Path;
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::common::{run_to, scenarios, scratch};
use gvcover_runner::{RunError, RunOptions, Scenario, evaluate, run};
use serde_json::Value;

/// The Section 5.2 square scenario shortened to `duration` seconds.
fn short_square(duration: f64) -> Scenario {
    let path = scenarios().join("planning-square.toml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("duration = 150.0", &format!("duration = {duration}"));
    Scenario::parse(&text, "short.toml".as_ref()).unwrap()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn run_writes_the_complete_set_and_final_toml_continues_it() {
    let dir = scratch("complete");
    let scenario = short_square(2.0);
    let stop = AtomicBool::new(false);
    let mut calls = 0;
    let summary = run(
        &scenario,
        &RunOptions {
            out_dir: dir.to_path_buf(),
            force: false,
        },
        &stop,
        &mut |_, _| calls += 1,
    )
    .unwrap();
    assert_eq!((summary.steps, calls), (10, 10));
    assert!(!summary.interrupted);
    let s = read_json(&dir.join("summary.json"));
    for key in [
        "scenario",
        "steps",
        "H",
        "coverage",
        "quality_ratio",
        "steps_h_fell",
        "largest_h_fall",
        "wall_time_s",
        "interrupted",
        "agents",
    ] {
        assert!(s.get(key).is_some(), "summary.json has no {key}");
    }
    let agent = &s["agents"][0];
    for key in ["position", "pan_deg", "tilt_deg", "half_fov_deg"] {
        assert!(agent.get(key).is_some(), "summary agents have no {key}");
    }
    assert!(
        s["H"].as_f64().unwrap() > s["H_initial"].as_f64().unwrap(),
        "H rose over the run"
    );
    // The time series: a header, the start and one row per step.
    let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let lines: Vec<&str> = series.lines().collect();
    assert_eq!(lines[0], "t,H,coverage,quality_ratio");
    assert_eq!(lines.len(), 1 + 1 + 10);
    assert!(lines[11].starts_with("2,"), "{}", lines[11]);
    let trajectory = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(
        trajectory.lines().next(),
        Some("t,agent,x,y,z,pan_deg,tilt_deg,half_fov_deg")
    );
    assert_eq!(trajectory.lines().count(), 1 + 11 * 6);
    // final.toml is a valid scenario whose evaluation is final.json's.
    let last = Scenario::load(&dir.join("final.toml")).unwrap();
    let final_json = read_json(&dir.join("final.json"));
    let h = evaluate(&last).unwrap().h;
    let reported = final_json["H"].as_f64().unwrap();
    assert!((h - reported).abs() <= 1e-9 * reported, "{h} vs {reported}");
    assert!((reported - summary.h).abs() == 0.0);
    assert!(final_json["agents"][0]["gradient"]["zoom"].is_f64());
    // Nothing temporary is left behind.
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "final.json",
            "final.toml",
            "summary.json",
            "timeseries.csv",
            "trajectory.csv"
        ]
    );
}

#[test]
fn runs_are_deterministic_apart_from_the_wall_time() {
    let (a, b) = (scratch("det-a"), scratch("det-b"));
    let scenario = short_square(1.0);
    for dir in [&a, &b] {
        run_to(&scenario, dir);
    }
    for name in [
        "final.toml",
        "final.json",
        "timeseries.csv",
        "trajectory.csv",
    ] {
        assert_eq!(
            std::fs::read(a.join(name)).unwrap(),
            std::fs::read(b.join(name)).unwrap(),
            "{name} differs"
        );
    }
    let (mut sa, mut sb) = (
        read_json(&a.join("summary.json")),
        read_json(&b.join("summary.json")),
    );
    sa["wall_time_s"] = Value::Null;
    sb["wall_time_s"] = Value::Null;
    assert_eq!(sa, sb);
}

#[test]
fn a_stopped_run_writes_everything_up_to_its_last_step_marked_interrupted() {
    let dir = scratch("stopped");
    let scenario = short_square(4.0);
    let stop = AtomicBool::new(false);
    let summary = run(
        &scenario,
        &RunOptions {
            out_dir: dir.to_path_buf(),
            force: false,
        },
        &stop,
        &mut |done, _| {
            if done == 3 {
                stop.store(true, Ordering::SeqCst);
            }
        },
    )
    .unwrap();
    assert!(summary.interrupted);
    assert_eq!((summary.steps, summary.steps_planned), (3, 20));
    assert_eq!(
        read_json(&dir.join("summary.json"))["interrupted"],
        Value::Bool(true)
    );
    let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    assert_eq!(series.lines().count(), 1 + 1 + 3);
    assert!(Scenario::load(&dir.join("final.toml")).is_ok());
}

#[test]
fn existing_results_are_kept_without_force() {
    let dir = scratch("existing");
    let scenario = short_square(0.4);
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        out_dir: dir.to_path_buf(),
        force: false,
    };
    run(&scenario, &options, &stop, &mut |_, _| ()).unwrap();
    let before = std::fs::read(dir.join("summary.json")).unwrap();
    match run(&scenario, &options, &stop, &mut |_, _| ()) {
        Err(RunError::OutputExists { dir: d }) => assert_eq!(d, *dir),
        other => panic!("expected OutputExists, got {other:?}"),
    }
    assert_eq!(std::fs::read(dir.join("summary.json")).unwrap(), before);
    run(
        &scenario,
        &RunOptions {
            out_dir: dir.to_path_buf(),
            force: true,
        },
        &stop,
        &mut |_, _| (),
    )
    .unwrap();
}

#[test]
fn gvcover_run_exit_codes() {
    let dir = scratch("cli");
    let scenarios = scenarios();
    let gvcover = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_gvcover"))
            .args(args)
            .output()
            .unwrap()
    };
    // A scenario without [control] cannot run.
    let no_control = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/no-control.toml");
    let out = gvcover(&[
        "run",
        no_control.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("[control]"));
    assert!(!dir.join("summary.json").exists());
    // A disk scenario runs (quietly, to a fresh directory), and a second run needs --force.
    let gv = scenarios.join("gv-square.toml");
    let out = gvcover(&[
        "run",
        gv.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "--quiet printed {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = read_json(&dir.join("summary.json"));
    assert_eq!(
        s["agents"][0].get("radius").and_then(Value::as_f64),
        Some(0.45)
    );
    let out = gvcover(&[
        "run",
        gv.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
}

#[test]
fn large_runs_need_yes_and_threads_do_not_change_results() {
    let gvcover = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_gvcover"))
            .args(args)
            .output()
            .unwrap()
    };
    // 2,000 disk agents × 20,000 steps: estimated well above the limit.
    let mut text = String::from(
        "name = \"big\"\n[region]\nouter = [[0, 0], [100, 0], [100, 100], [0, 100]]\n[sensor]\nkind = \"disk\"\n\
         [control]\nlaw = \"centroid\"\ndt = 0.1\nduration = 2000.0\n[control.gains]\nxy = 1.0\n",
    );
    for k in 0..2000 {
        text.push_str(&format!(
            "[[agents]]\nposition = [{}, {}]\nradius = 0.5\n",
            1.0 + (k % 45) as f64 * 2.2,
            1.0 + (k / 45) as f64 * 2.2
        ));
    }
    let dir = scratch("big");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("big.toml");
    std::fs::write(&file, text).unwrap();
    let out_dir = dir.join("out");
    let out = gvcover(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("2000 agents × 20000 steps") && err.contains("--yes"),
        "{err}"
    );
    assert!(
        !out_dir.exists(),
        "nothing is written before the confirmation"
    );

    // The same short run on one and on two threads writes the same bytes.
    let square = scenarios().join("planning-square.toml");
    let short = std::fs::read_to_string(square)
        .unwrap()
        .replace("duration = 150.0", "duration = 1.0");
    let short_file = dir.join("short.toml");
    std::fs::write(&short_file, short).unwrap();
    let (one, two) = (dir.join("one"), dir.join("two"));
    for (threads, d) in [("1", &one), ("2", &two)] {
        let out = gvcover(&[
            "--threads",
            threads,
            "run",
            short_file.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
            "-q",
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for name in ["timeseries.csv", "trajectory.csv", "final.json"] {
        assert_eq!(
            std::fs::read(one.join(name)).unwrap(),
            std::fs::read(two.join(name)).unwrap(),
            "{name}"
        );
    }
    assert_eq!(
        gvcover(&["--threads", "0", "eval", short_file.to_str().unwrap()])
            .status
            .code(),
        Some(2)
    );
}

/// The control issue's acceptance run: the Section 5.2 square scenario for its whole 150 s.
#[test]
fn paper_square_run_raises_h_respects_limits_and_counts_falls_as_recounted() {
    let path = scenarios().join("paper/5.2-case1-square.toml");
    let scenario = Scenario::load(&path).unwrap();
    let dir = scratch("paper-square");
    let summary = run_to(&scenario, &dir);
    assert_eq!(summary.steps, 750);
    assert!(
        summary.h > summary.h_initial,
        "{} → {}",
        summary.h_initial,
        summary.h
    );
    // Limits at every step: z ∈ [z_min + r^z, z_max − r^z] = [0.35, 2.25] once moving (the start
    // is the file's 0.5), |h| ≤ 30°, δ ∈ [15°, 35°], |h| + δ < 90°.
    let trajectory = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    for line in trajectory.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (z, tilt, fov) = (f[4], f[6], f[7]);
        assert!((0.35 - 1e-12..=2.25 + 1e-12).contains(&z), "{line}");
        assert!(
            tilt.abs() <= 30.0 + 1e-9 && (15.0 - 1e-9..=35.0 + 1e-9).contains(&fov),
            "{line}"
        );
        assert!(tilt.abs() + fov < 90.0, "{line}");
    }
    // The summary's fall count, recounted from the time series with the same rounding rule.
    let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let hs: Vec<f64> = series
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(hs.len(), 751);
    let (mut falls, mut largest) = (0u64, 0.0f64);
    for w in hs.windows(2) {
        if w[1] - w[0] < -gvcover_runner::simulate::H_ROUNDING_REL * w[0].abs() {
            falls += 1;
            largest = largest.max(w[0] - w[1]);
        }
    }
    assert_eq!(falls, summary.steps_h_fell);
    assert!((largest - summary.largest_h_fall).abs() <= 1e-12 * summary.h);
}

/// A swarm symmetric about x = 3 in the (symmetric) 6 m square stays symmetric: mirrored agents
/// have mirrored ground positions, equal altitudes and fields of view, and opposite tilts (pan 0).
#[test]
fn symmetric_swarm_stays_symmetric() {
    let text = r#"name = "mirror"
[region]
outer = [[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]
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
duration = 20.0
[control.gains]
xy = 0.25
z = 0.25
pan = 0.0005
tilt = 0.0005
zoom = 0.0005
[[agents]]
position = [2.4, 2.0, 0.8]
tilt_deg = 5.0
half_fov_deg = 22.0
[[agents]]
position = [3.6, 2.0, 0.8]
tilt_deg = -5.0
half_fov_deg = 22.0
[[agents]]
position = [1.5, 4.0, 1.1]
tilt_deg = -3.0
half_fov_deg = 18.0
[[agents]]
position = [4.5, 4.0, 1.1]
tilt_deg = 3.0
half_fov_deg = 18.0
"#;
    let scenario = Scenario::parse(text, "mirror.toml".as_ref()).unwrap();
    let dir = scratch("mirror");
    let summary = run_to(&scenario, &dir);
    let state = |i: usize| match &summary.agents[i] {
        gvcover_runner::simulate::AgentState::Ptz {
            position,
            tilt_deg,
            half_fov_deg,
            ..
        } => (*position, *tilt_deg, *half_fov_deg),
        other => panic!("{other:?}"),
    };
    for (a, b) in [(0, 1), (2, 3)] {
        let ((pa, ta, fa), (pb, tb, fb)) = (state(a), state(b));
        // The agents moved (the check is not of a frozen swarm) ...
        assert!(
            (pa[2] - if a == 0 { 0.8 } else { 1.1 }).abs() > 1e-3,
            "agent {a} did not climb"
        );
        // ... and stayed mirror images of each other.
        assert!(
            (pa[0] + pb[0] - 6.0).abs() < 1e-6,
            "x: {} + {}",
            pa[0],
            pb[0]
        );
        assert!(
            (pa[1] - pb[1]).abs() < 1e-6 && (pa[2] - pb[2]).abs() < 1e-6,
            "{pa:?} vs {pb:?}"
        );
        assert!(
            (ta + tb).abs() < 1e-5 && (fa - fb).abs() < 1e-5,
            "tilt {ta}, {tb}; fov {fa}, {fb}"
        );
    }
}

/// Every scenario file shipped (`scenarios/` and `scenarios/paper/`) parses, validates and runs
/// for three steps.
#[test]
fn every_shipped_scenario_runs_a_few_steps() {
    let root = scenarios();
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("paper")] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 20, "{} files", files.len());
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let full = Scenario::parse(&text, &file).unwrap_or_else(|e| panic!("{e}"));
        let dt = full
            .control()
            .unwrap_or_else(|| panic!("{}: no [control]", file.display()))
            .dt_s();
        let short: String = text
            .lines()
            .map(|l| {
                if l.trim_start().starts_with("duration =") {
                    format!("duration = {}", 3.0 * dt)
                } else if l.trim_start().starts_with("at_s =") {
                    // `[[events]]` inside the shortened run.
                    format!("at_s = {dt}")
                } else {
                    l.to_owned()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        let scenario = Scenario::parse(&short, &file).unwrap();
        let dir = scratch(&format!(
            "shipped-{}",
            file.file_stem().unwrap().to_string_lossy()
        ));
        let stop = AtomicBool::new(false);
        let summary = run(
            &scenario,
            &RunOptions {
                out_dir: dir.to_path_buf(),
                force: false,
            },
            &stop,
            &mut |_, _| (),
        )
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(summary.steps, 3, "{}", file.display());
        assert!(summary.h.is_finite() && (0.0..=1.0).contains(&summary.coverage));
    }
}
