//! Issue 16 ("real missions") in the runner: required and scale-free gains, `[control.limits]`,
//! the flown-run warning.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{run_to, scratch};
use gvcover_runner::{GainScale, Scenario};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn case1() -> String {
    std::fs::read_to_string(workspace().join("scenarios/paper/5.2-case1-square.toml")).unwrap()
}

fn err(text: &str) -> String {
    Scenario::parse(text, "m.toml".as_ref())
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

/// Removes the `[control.gains]` table (its header and the key lines after it).
fn without_gains(text: &str) -> String {
    let mut out = Vec::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with("[control.gains]") {
            skipping = true;
            continue;
        }
        if skipping && (line.starts_with('[') || line.trim().is_empty()) {
            skipping = false;
        }
        if !skipping {
            out.push(line);
        }
    }
    out.join("\n")
}

#[test]
fn missing_gains_table_is_an_error_not_zero_gains() {
    let text = without_gains(&case1());
    assert!(!text.contains("[control.gains]"));
    let e = err(&text);
    assert!(
        e.contains("control.gains") && e.contains("is required"),
        "{e}"
    );
}

#[test]
fn missing_gains_exit_2_from_the_command() {
    let dir = scratch("nogains");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("nogains.toml");
    std::fs::write(&file, without_gains(&case1())).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(["run", file.to_str().unwrap(), "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("control.gains"));
    assert!(!dir.join("out").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gain_scale_and_limits_are_read_checked_and_written_back() {
    let text = case1().replace(
        "[control.gains]",
        "[control.limits]\nhorizontal_speed = 0.05\nclimb_rate = 0.02\ndescent_rate = 0.01\n\
         pan_rate_deg_s = 10.0\ntilt_rate_deg_s = 5.0\nzoom_rate_deg_s = 2.0\n\n[control.gains]\nscale = \"region\"",
    );
    let s = Scenario::parse(&text, "m.toml".as_ref()).unwrap();
    let c = s.control().unwrap();
    assert_eq!(c.gain_scale(), GainScale::Region);
    let l = c.limits();
    assert_eq!(l.horizontal_speed_m_s, 0.05);
    assert_eq!(l.descent_m_s, 0.01);
    assert!((l.pan_rate_rad_s - 10f64.to_radians()).abs() < 1e-15);
    // Relative gains on the 6 m square: lengths times D²/M = 72/36, angles times 1/36.
    let g = c.stepper_gains(s.region(), s.density()).unwrap();
    assert!((g.xy - 0.25 * 2.0).abs() < 1e-12, "{g:?}");
    assert!((g.pan - 0.0005 / 36.0).abs() < 1e-15, "{g:?}");
    // final.toml keeps both.
    let back = Scenario::parse(&s.to_toml(), "back.toml".as_ref()).unwrap();
    let b = back.control().unwrap();
    assert_eq!(b.gain_scale(), GainScale::Region);
    assert_eq!(b.limits().horizontal_speed_m_s, 0.05);
    assert!((b.limits().zoom_rate_rad_s - l.zoom_rate_rad_s).abs() < 1e-15);

    let e = err(&text.replace("climb_rate = 0.02", "climb_rate = 0.0"));
    assert!(
        e.contains("control.limits.climb_rate = 0") && e.contains("positive"),
        "{e}"
    );
    let e = err(&text.replace("climb_rate = 0.02", "climb_rate = nan"));
    assert!(e.contains("control.limits.climb_rate"), "{e}");
    let e = err(&text.replace("scale = \"region\"", "scale = \"metres\""));
    assert!(e.contains("scale"), "{e}");
    let e = err(&text.replace("climb_rate = 0.02", "climb = 0.02"));
    assert!(e.contains("unknown field") && e.contains("climb"), "{e}");
}

#[test]
fn a_run_never_moves_faster_than_its_limits() {
    let text = case1()
        .replace("duration = 150.0", "duration = 4.0")
        .replace(
            "[control.gains]",
            "[control.limits]\nhorizontal_speed = 0.05\npan_rate_deg_s = 10.0\ntilt_rate_deg_s = 5.0\n\n[control.gains]",
        );
    let s = Scenario::parse(&text, "m.toml".as_ref()).unwrap();
    let dir = scratch("limits");
    let summary = run_to(&s, &dir);
    assert_eq!(summary.steps, 20);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let n = s.swarm().len();
    let mut fastest = 0.0f64;
    for w in rows.windows(n + 1).filter(|w| w[0][1] as usize == 0) {
        let (a, b) = (&w[0], &w[n]);
        let speed = (b[2] - a[2]).hypot(b[3] - a[3]) / (b[0] - a[0]);
        fastest = fastest.max(speed);
        assert!(speed <= 0.05 * (1.0 + 1e-9), "{speed} m/s at t = {}", b[0]);
        assert!((b[5] - a[5]).abs() / (b[0] - a[0]) <= 10.0 * (1.0 + 1e-9));
        assert!((b[6] - a[6]).abs() / (b[0] - a[0]) <= 5.0 * (1.0 + 1e-9));
    }
    // The cap binds: the paper's gains move the first agent faster than that at the start.
    assert!(fastest > 0.049, "{fastest}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_flown_run_that_leaves_its_uncertainty_warns_on_stderr() {
    let text = std::fs::read_to_string(
        workspace().join("scenarios/paper/5.2-case1-square-flown.toml"),
    )
    .unwrap()
    .replace("duration = 150.0", "duration = 6.0")
    .replace("xy = 0.25", "xy = 25.0")
    .replace(
        "[vehicle]                              # our choice: the default vehicle (docs/model.md)",
        "[vehicle]\nmax_speed = 0.01",
    );
    let dir = scratch("warn");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("slow.toml");
    std::fs::write(&file, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(["run", file.to_str().unwrap(), "--quiet", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("warning:") && stderr.contains("uncertainty"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
