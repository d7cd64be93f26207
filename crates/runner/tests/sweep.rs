//! `gvcover sweep`: the sweep file's checks, the results table, resuming after SIGKILL, shards
//! and their merge, failed runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use gvcover_runner::sweep::{Row, Sweep, run_id, run_one};
use serde_json::Value;

use crate::common::scratch;

fn base() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/scenarios/planning-square.toml")
        .canonicalize()
        .unwrap()
}

fn gvcover(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(args)
        .output()
        .unwrap()
}

/// A sweep file `name.toml` in `dir` over the shipped planning square, with `body` after `base`.
fn sweep_file(dir: &Path, name: &str, body: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    let text = format!(
        "base = {:?}\nname = {name:?}\n{body}",
        base().to_str().unwrap()
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// Two durations, three zoom gains, two seeds: twelve short runs.
const GRID: &str = r#"
[[axis]]
field = "control.duration"
values = [1.0, 2.0]
[[axis]]
field = "control.gains.zoom"
linspace = [0.0005, 0.0015, 3]
[ensemble]
seeds = 2
perturb_m = 1e-9
"#;

fn rows(dir: &Path) -> Vec<Row> {
    std::fs::read_to_string(dir.join("results.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn timeless(rows: &[Row]) -> Vec<Row> {
    rows.iter().map(Row::timeless).collect()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn run_sweep(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    gvcover(&args)
}

#[test]
fn sweep_writes_one_row_per_run_with_the_contract_columns() {
    let dir = scratch("sweep-table");
    let file = sweep_file(&dir, "grid", GRID);
    let out = dir.join("out");
    let o = run_sweep(&file, &out, &["--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = rows(&out);
    assert_eq!(rows.len(), 12);
    // Sweep order: duration slowest, then zoom, then seed.
    let first = &rows[0];
    assert_eq!(first.params["control.duration"], Value::from(1.0));
    assert_eq!(first.params["control.gains.zoom"], Value::from(0.0005));
    assert_eq!(first.seed, Some(1));
    assert_eq!(rows[1].seed, Some(2));
    assert_eq!(rows[2].params["control.gains.zoom"], Value::from(0.001));
    assert_eq!(rows[11].params["control.gains.zoom"], Value::from(0.0015));
    for r in &rows {
        // The axis value reached the run: the duration is the time simulated.
        let duration = r.params["control.duration"].as_f64().unwrap();
        assert!((r.t_s.unwrap() - duration).abs() < 1e-9, "{r:?}");
        assert_eq!(r.steps, Some((duration / 0.2).round() as u64));
        assert!(r.error.is_none());
        let c = r.coverage.unwrap();
        assert!(c > 0.0 && c < 1.0);
        let params: Vec<(String, toml::Value)> = r
            .params
            .iter()
            .map(|(k, v)| (k.clone(), toml::Value::Float(v.as_f64().unwrap())))
            .collect();
        assert_eq!(r.run_id, run_id(&params, r.seed));
    }
    let ids: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.run_id.as_str()).collect();
    assert_eq!(ids.len(), 12);
    // Every JSON line has the documented keys.
    let line: Value = serde_json::from_str(
        std::fs::read_to_string(out.join("results.jsonl"))
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    for key in [
        "run_id",
        "params",
        "seed",
        "H",
        "coverage",
        "quality_ratio",
        "steps_h_fell",
        "t_s",
        "wall_time_s",
        "H_initial",
        "steps",
        "error",
    ] {
        assert!(line.get(key).is_some(), "no {key} in {line}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "run_id,seed,control.duration,control.gains.zoom,scenario,law,steps,steps_planned,t_s,H,H_initial,coverage,quality_ratio,steps_h_fell,largest_h_fall,halvings,interrupted,wall_time_s,error"
    );
    assert_eq!(lines.count(), 12);
    // No run directories are left behind without --keep-runs.
    assert!(!out.join(".work").exists());
    assert!(!out.join("runs").exists());
    // The same sweep one run at a time gives the same table.
    let serial = dir.join("serial");
    let o = run_sweep(&file, &serial, &["--jobs", "1", "--keep-runs"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(timeless(&rows), timeless(&self::rows(&serial)));
    assert!(
        serial
            .join("runs")
            .join(&rows[0].run_id)
            .join("summary.json")
            .exists()
    );
    // A single point run on its own gives its row of the table.
    let r = &rows[5];
    let params: Vec<(String, toml::Value)> = r
        .params
        .iter()
        .map(|(k, v)| (k.clone(), toml::Value::Float(v.as_f64().unwrap())))
        .collect();
    let text = std::fs::read_to_string(base()).unwrap();
    let one = run_one(&text, &base(), &params, r.seed, 1e-9, None);
    assert_eq!(one.timeless(), r.timeless());
}

#[test]
fn ensemble_starts_move_by_at_most_perturb_m() {
    let dir = scratch("sweep-perturb");
    let file = sweep_file(&dir, "ens", "[ensemble]\nseeds = 8\nperturb_m = 1e-3\n");
    let sweep = Sweep::load(&file).unwrap();
    assert_eq!(sweep.runs.len(), 8);
    let base = gvcover_runner::Scenario::load(&base()).unwrap();
    let gvcover_runner::Swarm::Ptz { agents: a0, .. } = base.swarm() else {
        panic!("a PTZ base")
    };
    let mut moved = 0.0f64;
    for run in &sweep.runs {
        let (_, s) = sweep.scenario(run).unwrap();
        let gvcover_runner::Swarm::Ptz { agents, .. } = s.swarm() else {
            panic!("a PTZ run")
        };
        for (a, b) in agents.iter().zip(a0) {
            let d = (a.pose.q.x - b.pose.q.x).hypot(a.pose.q.y - b.pose.q.y);
            assert!(d <= 1e-3 * (1.0 + 1e-9), "moved by {d}");
            assert_eq!(a.pose.z_m, b.pose.z_m);
            moved = moved.max(d);
        }
    }
    assert!(moved > 1e-4, "the starts hardly moved: {moved}");
}

#[test]
fn invalid_runs_are_refused_naming_the_file_the_axis_and_the_run() {
    let dir = scratch("sweep-invalid");
    let file = sweep_file(
        &dir,
        "fov",
        "[[axis]]\nfield = \"control.duration\"\nvalues = [1.0]\n[[axis]]\nfield = \"agents[*].half_fov_deg\"\nvalues = [20.0, 40.0]\n",
    );
    let out = dir.join("out");
    let o = run_sweep(&file, &out, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("fov.toml"), "{e}");
    assert!(e.contains("axis[1] (agents[*].half_fov_deg)"), "{e}");
    assert!(e.contains("run 2 of 2"), "{e}");
    assert!(e.contains("agents[0].half_fov_deg = 40"), "{e}");
    assert!(!out.exists(), "something ran");
}

#[test]
fn axis_path_outside_the_scenario_format_is_an_error_before_anything_runs() {
    let dir = scratch("sweep-unknown");
    let file = sweep_file(
        &dir,
        "typo",
        "[[axis]]\nfield = \"control.gains.zooom\"\nvalues = [0.1]\n",
    );
    let out = dir.join("out");
    let o = run_sweep(&file, &out, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("axis[0] (control.gains.zooom)"), "{e}");
    assert!(e.contains("does not exist in the scenario format"), "{e}");
    assert!(!out.exists());
    // An index past the base scenario's agents, too.
    let file = sweep_file(
        &dir,
        "index",
        "[[axis]]\nfield = \"agents[9].pan_deg\"\nvalues = [1.0]\n",
    );
    let o = run_sweep(&file, &out, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("agents[9]: the base scenario's agents has 6 elements"),
        "{e}"
    );
}

#[test]
fn bad_sweep_input_exits_2_with_the_message() {
    let dir = scratch("sweep-bad");
    let out = dir.join("out");
    let ok = sweep_file(
        &dir,
        "ok",
        "[[axis]]\nfield = \"control.duration\"\nvalues = [0.4]\n",
    );
    let cases: Vec<(PathBuf, Vec<&str>, &str)> = vec![
        (
            sweep_file(
                &dir,
                "empty",
                "[[axis]]\nfield = \"control.duration\"\nvalues = []\n",
            ),
            vec![],
            "axis[0].values: is empty",
        ),
        (
            sweep_file(
                &dir,
                "zero",
                "[[axis]]\nfield = \"control.duration\"\nlinspace = [1.0, 2.0, 0]\n",
            ),
            vec![],
            "axis[0].linspace",
        ),
        (
            {
                let p = dir.join("nobase.toml");
                std::fs::write(&p, "base = \"missing.toml\"\nname = \"x\"\n").unwrap();
                p
            },
            vec![],
            "missing.toml",
        ),
        (
            sweep_file(
                &dir,
                "unknown",
                "[[axis]]\nfeild = \"control.duration\"\nvalues = [1.0]\n",
            ),
            vec![],
            "unknown field",
        ),
        (ok.clone(), vec!["--shard", "1/0"], "N must be at least 1"),
        (ok.clone(), vec!["--shard", "2/2"], "K must be below N"),
        (ok.clone(), vec!["--jobs", "0"], "--jobs must be at least 1"),
        (
            dir.join("absent.toml"),
            vec![],
            "cannot read the sweep file",
        ),
    ];
    for (file, extra, expected) in cases {
        let o = run_sweep(&file, &out, &extra);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {e}", file.display());
        assert!(e.contains(expected), "{}: {e}", file.display());
    }
    assert!(!out.exists());
}

#[test]
fn failed_run_is_recorded_and_the_sweep_goes_on_then_exits_1_naming_it() {
    let dir = scratch("sweep-failed");
    let file = sweep_file(
        &dir,
        "fail",
        "[[axis]]\nfield = \"control.duration\"\nvalues = [0.4, 0.6, 0.8]\n",
    );
    let out = dir.join("out");
    // A file where the second run's directory must go makes that run fail.
    let victim = run_id(
        &[("control.duration".into(), toml::Value::Float(0.6))],
        None,
    );
    std::fs::create_dir_all(out.join("runs")).unwrap();
    std::fs::write(out.join("runs").join(&victim), "in the way").unwrap();
    let o = run_sweep(&file, &out, &["--keep-runs"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains(&format!("run {victim} failed")), "{e}");
    let rows = rows(&out);
    assert_eq!(rows.len(), 3);
    assert!(
        rows[1].error.as_deref().unwrap().contains("cannot write"),
        "{:?}",
        rows[1]
    );
    assert!(rows[1].coverage.is_none());
    assert!(rows[0].error.is_none() && rows[2].error.is_none());
}

/// SplitMix64, for the kill times.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[test]
fn sweep_killed_repeatedly_at_random_moments_ends_with_the_same_table() {
    let dir = scratch("sweep-kill");
    let file = sweep_file(
        &dir,
        "kill",
        "[[axis]]\nfield = \"control.duration\"\nvalues = [2.0, 3.0, 4.0]\n[ensemble]\nseeds = 6\nperturb_m = 1e-9\n",
    );
    let reference = dir.join("reference");
    let started = std::time::Instant::now();
    let o = run_sweep(&file, &reference, &["--jobs", "1"]);
    // Kill times are drawn within a sixth of the one-job sweep's time (a third of the work with
    // two jobs per attempt at most, so at least three kills before it can finish), so that the kills
    // land inside the work however fast the machine is (a fixed window let a quiet machine
    // finish the whole sweep before the third kill).
    let window_us = (started.elapsed().as_micros() as u64 / 6).max(20_000);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let want = timeless(&rows(&reference));
    assert_eq!(want.len(), 18);

    let out = dir.join("out");
    let mut rng = 20261219u64;
    let (mut kills, mut finished) = (0, false);
    for _ in 0..200 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_gvcover"))
            .args([
                "sweep",
                file.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
                "--jobs",
                "2",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // At start-up, mid-run, mid-append or at the final rewrite.
        std::thread::sleep(Duration::from_micros(next(&mut rng) % window_us));
        match child.try_wait().unwrap() {
            Some(status) => {
                assert_eq!(status.code(), Some(0));
                finished = true;
                break;
            }
            None => {
                // SIGKILL on Unix.
                child.kill().unwrap();
                child.wait().unwrap();
                kills += 1;
            }
        }
    }
    assert!(finished, "the sweep never finished between kills");
    assert!(
        kills >= 3,
        "only {kills} kills: the test did not interrupt the sweep"
    );
    // Started once more after the last kill or finish, it completes with the same table.
    let o = run_sweep(&file, &out, &["--jobs", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(timeless(&rows(&out)), want);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 19);
}

#[test]
fn half_written_last_line_is_repaired_and_its_run_made_again() {
    let dir = scratch("sweep-repair");
    let file = sweep_file(
        &dir,
        "repair",
        "[[axis]]\nfield = \"control.duration\"\nvalues = [0.4, 0.6, 0.8]\n",
    );
    let out = dir.join("out");
    assert_eq!(run_sweep(&file, &out, &[]).status.code(), Some(0));
    let want = timeless(&rows(&out));
    let path = out.join("results.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    // Cut the last line in the middle, as a kill during the append would.
    std::fs::write(&path, &text[..text.len() - 40]).unwrap();
    let o = gvcover(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(e.contains("3 runs recorded (2 resumed"), "{e}");
    assert_eq!(timeless(&rows(&out)), want);
}

#[test]
fn shards_merge_into_the_unsharded_table_and_other_sweeps_are_refused() {
    let dir = scratch("sweep-shards");
    let file = sweep_file(&dir, "grid", GRID);
    let whole = dir.join("whole");
    assert_eq!(run_sweep(&file, &whole, &[]).status.code(), Some(0));
    let mut shards = Vec::new();
    let mut sizes = Vec::new();
    for k in 0..5 {
        let d = dir.join(format!("shard{k}"));
        let o = run_sweep(&file, &d, &["--shard", &format!("{k}/5")]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        sizes.push(rows(&d).len());
        shards.push(d);
    }
    assert_eq!(sizes, vec![3, 3, 2, 2, 2]);
    let merged = dir.join("merged");
    let mut args = vec!["sweep", "merge"];
    let names: Vec<String> = shards
        .iter()
        .rev()
        .map(|d| d.to_str().unwrap().to_owned())
        .collect();
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = gvcover(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(timeless(&rows(&merged)), timeless(&rows(&whole)));
    // A shard missing: merged, but exit 1 saying so.
    let partial = dir.join("partial");
    let o = gvcover(&[
        "sweep",
        "merge",
        &names[0],
        &names[1],
        "--out",
        partial.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("in no shard's results"),
        "{}",
        stderr(&o)
    );
    // A shard of another sweep file is refused.
    let other_file = sweep_file(
        &dir,
        "other",
        "[[axis]]\nfield = \"control.duration\"\nvalues = [0.4]\n",
    );
    let other = dir.join("other-out");
    assert_eq!(run_sweep(&other_file, &other, &[]).status.code(), Some(0));
    let refused = dir.join("refused");
    let o = gvcover(&[
        "sweep",
        "merge",
        &names[0],
        other.to_str().unwrap(),
        "--out",
        refused.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("another sweep"), "{e}");
    assert!(!refused.exists());
    // And so is running another sweep into a sweep's directory, or another shard.
    let o = run_sweep(&other_file, &whole, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = run_sweep(&file, &shards[0], &["--shard", "1/5"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// A resumed sweep reads its rows back from `results.jsonl`: every float must come back bit for
/// bit (serde_json's default parser is one ulp off on some, 0.009346207101510587 among them, which
/// made a resumed table differ from an uninterrupted one).
#[test]
fn rows_read_back_are_the_numbers_written_bit_for_bit() {
    let dir = scratch("sweep-float-roundtrip");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("results.jsonl");
    let mut x = 0x2545_f491_4f6c_dd1d_u64;
    let mut values = vec![
        0.009_346_207_101_510_587,
        0.317_526_507_335_613_9,
        1e-300,
        5e-324,
    ];
    for _ in 0..2000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = f64::from_bits(x);
        if v.is_finite() {
            values.push(v);
        }
    }
    let mut text = String::new();
    for (i, v) in values.iter().enumerate() {
        let mut row = serde_json::json!({
            "run_id": format!("{i:016x}"), "params": {}, "seed": null, "wall_time_s": 0.0,
        });
        row["coverage"] = serde_json::json!(v);
        text.push_str(&row.to_string());
        text.push('\n');
    }
    std::fs::write(&path, text).unwrap();
    let rows = gvcover_runner::sweep::results::read_rows(&path).unwrap();
    assert_eq!(rows.len(), values.len());
    for (row, v) in rows.iter().zip(&values) {
        assert_eq!(row.coverage.map(f64::to_bits), Some(v.to_bits()), "{v:e}");
    }
}
