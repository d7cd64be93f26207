//! `cargo xtask noise-figures`: the figures of noisy localisation and limited communication
//! (issue 17, parts 2 and 4), in `docs/figures/`:
//!
//! - `noise-coverage.png`: the true and the guaranteed coverage over the shipped noisy run
//!   (`scenarios/noise-square.toml`);
//! - `communication-range.csv` and `communication-range.png`: the study of the final coverage
//!   and `H` against the communication range on `scenarios/communication-square.toml`, with the
//!   full-information run for reference.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Result, anyhow};
use gvcover_plot::{Series, Style, line_chart};
use gvcover_runner::{Scenario, Simulation};

/// The ranges of the study, metres (the safe range of the scenario is 2.2 m).
const RANGES_M: [f64; 10] = [0.0, 0.4, 0.8, 1.0, 1.2, 1.4, 1.6, 2.0, 2.2, 3.0];

fn load(root: &Path, file: &str) -> Result<(Scenario, String)> {
    let text = std::fs::read_to_string(root.join(file))?;
    let s = Scenario::parse(&text, file.as_ref()).map_err(|e| anyhow!("{e}"))?;
    Ok((s, text))
}

/// Runs `scenario` to its end: each state's `(t, coverage, H, extras…)`.
fn run(scenario: &Scenario) -> Result<Vec<Vec<f64>>> {
    let mut sim = Simulation::new(scenario).map_err(|e| anyhow!("{e}"))?;
    let row = |sim: &Simulation| {
        let e = sim.evaluation();
        let mut r = vec![sim.time_s(), e.coverage, e.h];
        r.extend_from_slice(sim.series_extras());
        r
    };
    let mut rows = vec![row(&sim)];
    for _ in 0..sim.steps_planned() {
        sim.step().map_err(|e| anyhow!("{e}"))?;
        rows.push(row(&sim));
    }
    Ok(rows)
}

pub(crate) fn noise_figures(root: &Path) -> Result<()> {
    let dir = root.join("docs/figures");
    let style = Style::default();

    let (noisy, _) = load(root, "scenarios/noise-square.toml")?;
    let rows = run(&noisy)?;
    let series = |col: usize| rows.iter().map(|r| (r[0], 100.0 * r[col])).collect();
    line_chart(
        &dir.join("noise-coverage.png"),
        "noise-square: uniform localisation noise in the uncertainty sets",
        "t (s)",
        "coverage (%)",
        &[
            Series {
                name: "true coverage (true footprints at the true positions)".into(),
                points: series(3),
            },
            Series {
                name: "guaranteed coverage (planner, at the estimates)".into(),
                points: series(1),
            },
        ],
        &Style {
            height: style.height / 2,
            ..style
        },
    )?;
    let least = rows
        .iter()
        .map(|r| r[3] - r[1])
        .fold(f64::INFINITY, f64::min);
    let last = rows.last().ok_or_else(|| anyhow!("no rows"))?;
    eprintln!(
        "noise-square: final guaranteed coverage {:.2} %, true {:.2} %, smallest margin {:.3} points",
        100.0 * last[1],
        100.0 * last[3],
        100.0 * least
    );

    let file = "scenarios/communication-square.toml";
    let (_, text) = load(root, file)?;
    let full_text = text.replace("[communication]\nrange_m = 1.2\n", "");
    let full = Scenario::parse(&full_text, file.as_ref()).map_err(|e| anyhow!("{e}"))?;
    let reference = run(&full)?;
    let reference = reference.last().ok_or_else(|| anyhow!("no rows"))?.clone();
    let mut csv = String::from("range_m,coverage,H,H_local,coverage_full,H_full\n");
    let mut coverage = Vec::new();
    let mut h = Vec::new();
    for r in RANGES_M {
        let t = text.replace("range_m = 1.2", &format!("range_m = {r}"));
        let s = Scenario::parse(&t, file.as_ref()).map_err(|e| anyhow!("{e}"))?;
        let rows = run(&s)?;
        let end = rows.last().ok_or_else(|| anyhow!("no rows"))?;
        writeln!(
            csv,
            "{r},{},{},{},{},{}",
            end[1], end[2], end[3], reference[1], reference[2]
        )?;
        coverage.push((r, 100.0 * end[1]));
        h.push((r, 100.0 * end[2] / 64.0));
        eprintln!(
            "communication-square: range {r} m: coverage {:.2} %, H {:.4}, H_local {:.4}",
            100.0 * end[1],
            end[2],
            end[3]
        );
    }
    std::fs::write(dir.join("communication-range.csv"), csv)?;
    let (x0, x1) = (RANGES_M[0], RANGES_M[RANGES_M.len() - 1]);
    line_chart(
        &dir.join("communication-range.png"),
        "communication-square: final coverage against communication range (20 s)",
        "communication range (m); safe range 2 r^s + 2 r^u = 2.2 m",
        "% of the square",
        &[
            Series {
                name: "coverage, limited range".into(),
                points: coverage,
            },
            Series {
                name: "coverage, full information".into(),
                points: vec![(x0, 100.0 * reference[1]), (x1, 100.0 * reference[1])],
            },
            Series {
                name: "H / |Ω|, limited range".into(),
                points: h,
            },
        ],
        &Style {
            height: style.height / 2,
            ..style
        },
    )?;
    Ok(())
}
