use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn gvcover(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(args)
        .output()
        .unwrap()
}

fn scenarios() -> Vec<PathBuf> {
    crate::common::shipped_scenarios()
}

fn number(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {v}"))
}

#[test]
fn eval_json_on_every_shipped_scenario_has_the_documented_keys_and_balances() {
    let files = scenarios();
    assert!(files.len() >= 4, "scenarios/ holds {} files", files.len());
    for file in files {
        let out = gvcover(&["eval", file.to_str().unwrap(), "--json"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{}: {stderr}", file.display());
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        for key in [
            "scenario",
            "sensor",
            "partition",
            "region_area",
            "region_measure",
            "H",
            "coverage",
            "quality_ratio",
            "neutral_measure",
            "ties",
            "agents",
        ] {
            assert!(v.get(key).is_some(), "{}: no key {key}", file.display());
        }
        let agents = v["agents"].as_array().unwrap();
        assert!(!agents.is_empty());
        let mut cells = 0.0;
        for (i, a) in agents.iter().enumerate() {
            assert_eq!(a["index"].as_u64(), Some(i as u64));
            for key in [
                "quality",
                "footprint",
                "guaranteed_footprint",
                "cell",
                "cell_measure",
                "covered_measure",
            ] {
                assert!(
                    a.get(key).is_some(),
                    "{}: agents[{i}] has no {key}",
                    file.display()
                );
            }
            assert!(a["footprint"].as_array().unwrap().len() >= 3);
            // GeoJSON MultiPolygon coordinates: polygons of closed rings of [x, y].
            for poly in a["cell"].as_array().unwrap() {
                for ring in poly.as_array().unwrap() {
                    let ring = ring.as_array().unwrap();
                    assert!(ring.len() >= 4);
                    assert_eq!(ring.first(), ring.last());
                    assert_eq!(ring[0].as_array().unwrap().len(), 2);
                }
            }
            // The covered part of a cell lies in it. For disk sensors the two are flattened
            // independently (the covered cell from a box around the guaranteed disk, so that far
            // agents take no part in it: docs/model.md §13), so they agree to the flattening's
            // accuracy: a chord turning by θ = max_turn_rad = 0.015 loses at most θ²/6 = 3.75e-5
            // of an area (Tolerance); measured up to 1.05e-5 (communication-square, agent 4).
            let (covered, cell) = (number(a, "covered_measure"), number(a, "cell_measure"));
            assert!(
                covered <= cell * (1.0 + 3.75e-5) + 1e-12,
                "{}: agents[{i}] covers {covered} of a cell of {cell}",
                file.display()
            );
            cells += number(a, "cell_measure");
        }
        let ties: f64 = v["ties"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| number(t, "measure"))
            .sum();
        let total = number(&v, "region_measure");
        let coverage = number(&v, "coverage");
        assert!((0.0..=1.0).contains(&coverage));
        match v["sensor"].as_str().unwrap() {
            "ptz" => {
                assert_eq!(v["partition"], "quality");
                // W_i, the ties and the neutral zone partition Ω.
                let sum = cells + ties + number(&v, "neutral_measure");
                assert!(
                    (sum - total).abs() < 1e-6 * total,
                    "{}: {sum} vs {total}",
                    file.display()
                );
                assert!(agents.iter().all(|a| a["quality"].is_f64()));
            }
            "disk" => {
                assert!(agents.iter().all(|a| a["quality"].is_null()));
                let sum = cells + number(&v, "neutral_measure");
                assert!(
                    (sum - total).abs() < 1e-6 * total,
                    "{}: {sum} vs {total}",
                    file.display()
                );
            }
            other => panic!("sensor {other}"),
        }
    }
}

#[test]
fn eval_table_names_the_figures() {
    let file = crate::common::scenarios().join("planning-square.toml");
    let out = gvcover(&["eval", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    for word in [
        "planning-square",
        "H ",
        "coverage",
        "quality ratio",
        "agent",
        "tie",
    ] {
        assert!(text.contains(word), "no {word:?} in\n{text}");
    }
}

#[test]
fn planning_square_start_matches_the_closed_form() {
    // Six nadir cameras at z = 0.5, δ = 20°, r^q = r^z = 0.05, paper erosion: each guaranteed
    // footprint is the disk of radius 0.45 tan 20° − 0.05 (the lower extreme); agents 0 and 1 are
    // 0.1 apart, so their disks overlap in a lens and tie (equal quality).
    let file = crate::common::scenarios().join("planning-square.toml");
    let out = gvcover(&["eval", file.to_str().unwrap(), "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = 0.45 * 20f64.to_radians().tan() - 0.05;
    let d = 0.1;
    let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
    let disk = std::f64::consts::PI * r * r;
    let covered = 6.0 * disk - lens;
    let coverage = number(&v, "coverage");
    assert!(
        (coverage - covered / 36.0).abs() < 1e-4 * coverage,
        "{coverage} vs {}",
        covered / 36.0
    );
    let ties = v["ties"].as_array().unwrap();
    assert_eq!(ties.len(), 1);
    assert_eq!(ties[0]["agents"], serde_json::json!([0, 1]));
    assert!((number(&ties[0], "measure") - lens).abs() < 1e-4 * lens);
}

/// Runs `gvcover eval` on a broken file and returns its standard error.
fn rejects(name: &str) -> String {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let out = gvcover(&["eval", file.to_str().unwrap()]);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
    assert!(out.stdout.is_empty(), "{name}: printed a result");
    assert!(
        stderr.contains(name),
        "{name}: the message does not name the file: {stderr}"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("RUST_BACKTRACE"),
        "{stderr}"
    );
    stderr
}

#[test]
fn broken_files_exit_with_2_and_name_the_problem() {
    let cases = [
        (
            "bad-toml.toml",
            vec!["bad-toml.toml:14:1:", "TOML syntax error"],
        ),
        (
            "unknown-field.toml",
            vec![":15:1:", "agents[0].zoom_deg", "unknown field"],
        ),
        (
            "nan.toml",
            vec![":13:18:", "agents[0].position[1] = nan", "finite"],
        ),
        (
            "self-intersecting.toml",
            vec![":4:9:", "region.outer", "intersect"],
        ),
        (
            "horizon.toml",
            vec![":13:12:", "agents[0].tilt_deg", "below 90"],
        ),
        (
            "empty-agents.toml",
            vec![":2:10:", "agents", "at least one agent"],
        ),
    ];
    for (file, words) in cases {
        let stderr = rejects(file);
        for w in words {
            assert!(stderr.contains(w), "{file}: no {w:?} in {stderr}");
        }
    }
}

#[test]
fn every_problem_of_a_file_is_reported() {
    let stderr = rejects("several-problems.toml");
    for w in [
        "14:23: agents[0].position[2] = 5: the altitude must lie in [0.3, 2.3]",
        "19:16: agents[1].half_fov_deg = 50: must lie in [15, 35]",
        "24:30: agents[2].uncertainty.horizontal = -0.1: must not be negative",
    ] {
        assert!(stderr.contains(w), "no {w:?} in {stderr}");
    }
}

#[test]
fn missing_file_and_bad_usage_are_input_errors() {
    let out = gvcover(&["eval", "/nonexistent/scenario.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/scenario.toml"));
    let out = gvcover(&["eval"]);
    assert_eq!(out.status.code(), Some(2));
    let out = gvcover(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
    let out = gvcover(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
}

/// `gvcover run` of every shipped scenario, shortened to six steps (an event moved to the third),
/// ends with exit 0 and a run directory that reads back whole, with its replay and figures: a
/// feature whose outputs the readers of a run cannot take (the failure case's did not) fails here.
#[test]
fn run_of_every_shipped_scenario_writes_a_run_directory_that_reads_back() {
    let mut files = scenarios();
    files.extend(crate::common::shipped_scenarios_in("missions"));
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let dt: f64 = text
            .lines()
            .find_map(|l| l.trim().strip_prefix("dt = "))
            .map_or(0.2, |v| v.trim().parse().unwrap());
        let short: Vec<String> = text
            .lines()
            .map(|l| match l.trim() {
                t if t.starts_with("duration = ") => format!("duration = {}", 6.0 * dt),
                t if t.starts_with("at_s = ") => format!("at_s = {}", 2.0 * dt),
                _ => l.to_string(),
            })
            .collect();
        let name = file.file_stem().unwrap().to_str().unwrap();
        let dir = crate::common::scratch(&format!("shipped-run-{name}"));
        std::fs::create_dir_all(&dir).unwrap();
        // With the other files of its directory, so that those it names (GeoJSON, rasters,
        // CSV) resolve.
        for e in std::fs::read_dir(file.parent().unwrap()).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() {
                std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
            }
        }
        let copy = dir.join(file.file_name().unwrap());
        std::fs::write(&copy, short.join("\n")).unwrap();
        let out = dir.join("run");
        let o = gvcover(&[
            "run",
            copy.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{}: {stderr}", file.display());
        for f in [
            "summary.json",
            "final.toml",
            "replay.html",
            "figures/partition.png",
        ] {
            assert!(out.join(f).exists(), "{}: no {f}", file.display());
        }
        let run = gvcover_runner::RunData::read(&out)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(run.trajectory.steps(), 7, "{}", file.display());
    }
}
