//! The studies of the reproduction, made with the sweep machinery of `gvcover-runner`:
//!
//! - the Section 5.2 ensembles (`scenarios/studies/*-ensemble.toml`): each case from 32 starts
//!   moved by at most 1e-9 m, run by `cargo xtask reproduce`; their statistics go to
//!   `docs/reproduction-ensemble.json` and a section of `docs/reproduction.md`, and `--check`
//!   compares them with [`TOLERANCE_PP`] rather than digit for digit;
//! - the calibration study (`scenarios/studies/calibration-5.2-case*.toml`): too long for CI, so
//!   its results are committed under `scenarios/studies/calibration/` and only tabulated here.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result, bail};
use gvcover_runner::sweep::results::read_rows;
use gvcover_runner::sweep::{ExecuteOptions, Row, Shard, Sweep, execute};
use serde::{Deserialize, Serialize};

/// The ensemble sweep files and the scenario each perturbs.
pub(crate) const ENSEMBLES: [(&str, &str); 7] = [
    (
        "scenarios/studies/5.2-case1-ensemble.toml",
        "5.2-case1-square",
    ),
    (
        "scenarios/studies/5.2-case2-ensemble.toml",
        "5.2-case2-rectangle",
    ),
    (
        "scenarios/studies/5.2-case3-ensemble.toml",
        "5.2-case3-concave",
    ),
    (
        "scenarios/studies/5.2-case4-uniform-zmax2.3-ensemble.toml",
        "5.2-case4-uniform-zmax2.3",
    ),
    (
        "scenarios/studies/5.2-case4-uniform-zmax5-ensemble.toml",
        "5.2-case4-uniform-zmax5",
    ),
    (
        "scenarios/studies/5.2-case4-gaussian-2.6-2-ensemble.toml",
        "5.2-case4-gaussian-2.6-2",
    ),
    (
        "scenarios/studies/5.2-case4-gaussian-2-4.2-ensemble.toml",
        "5.2-case4-gaussian-2-4.2",
    ),
];

/// How far, in percentage points, `--check` lets each statistic move: the median, the 10 % and
/// 90 % quantiles, the minimum and maximum. An ensemble of chaotic runs is a sample; a change of
/// the code at the level of rounding draws another sample of the same spread, which moves the
/// median of 32 runs by about a point and the extremes by several.
pub(crate) const TOLERANCE_PP: Tolerances = Tolerances {
    median: 3.0,
    quantile: 5.0,
    extreme: 10.0,
};

/// Tolerances of `--check`, percentage points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tolerances {
    pub(crate) median: f64,
    pub(crate) quantile: f64,
    pub(crate) extreme: f64,
}

/// The statistics of one quantity over one ensemble, percent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Stats {
    pub(crate) case: String,
    pub(crate) sweep: String,
    pub(crate) quantity: String,
    pub(crate) runs: usize,
    pub(crate) failed: usize,
    pub(crate) unperturbed: f64,
    pub(crate) median: f64,
    pub(crate) p10: f64,
    pub(crate) p90: f64,
    pub(crate) min: f64,
    pub(crate) max: f64,
}

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// The `q` quantile of sorted values, linear between order statistics.
pub(crate) fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    #[allow(clippy::cast_precision_loss)]
    let pos = q * (sorted.len() - 1) as f64;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    #[allow(clippy::cast_precision_loss)]
    let f = pos - lo as f64;
    sorted[lo] + (sorted[hi] - sorted[lo]) * f
}

fn stats_of(case: &str, sweep: &str, quantity: &str, unperturbed: f64, rows: &[Row]) -> Stats {
    let mut v: Vec<f64> = rows
        .iter()
        .filter_map(|r| match quantity {
            "coverage" => r.coverage,
            _ => r.quality_ratio,
        })
        .map(|x| 100.0 * x)
        .collect();
    v.sort_by(f64::total_cmp);
    Stats {
        case: case.to_owned(),
        sweep: sweep.to_owned(),
        quantity: quantity.to_owned(),
        runs: rows.len(),
        failed: rows.iter().filter(|r| r.error.is_some()).count(),
        unperturbed: round2(unperturbed),
        median: round2(quantile(&v, 0.5)),
        p10: round2(quantile(&v, 0.1)),
        p90: round2(quantile(&v, 0.9)),
        min: round2(v.first().copied().unwrap_or(f64::NAN)),
        max: round2(v.last().copied().unwrap_or(f64::NAN)),
    }
}

/// Runs the ensembles (afresh, in `target/reproduce/ensembles/`) and returns their statistics;
/// `unperturbed(case)` gives the single run's coverage and quality ratio, in `[0, 1]`.
pub(crate) fn run_ensembles(
    root: &Path,
    unperturbed: &dyn Fn(&str) -> Option<(f64, f64)>,
) -> Result<Vec<Stats>> {
    let mut out = Vec::new();
    let jobs = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    for (file, case) in ENSEMBLES {
        let sweep = Sweep::load(&root.join(file)).map_err(|e| anyhow::anyhow!("{e}"))?;
        let dir = root
            .join("target/reproduce/ensembles")
            .join(&sweep.file.name);
        // Afresh: a resumed sweep would keep rows of an older build.
        if dir.exists() {
            std::fs::remove_dir_all(&dir).with_context(|| format!("removing {}", dir.display()))?;
        }
        let total = sweep.runs.len();
        let outcome = execute(
            &sweep,
            &ExecuteOptions {
                out_dir: dir,
                jobs,
                shard: Shard::ALL,
                keep_runs: false,
            },
            &mut |p| eprint!("\r{}: {}/{} runs   ", sweep.file.name, p.done, total),
        )
        .map_err(|e| anyhow::anyhow!("{e}"))?;
        eprintln!();
        if let Some(r) = outcome.failed().first() {
            bail!(
                "{file}: run {} failed: {}",
                r.run_id,
                r.error.as_deref().unwrap_or_default()
            );
        }
        let (c0, q0) = unperturbed(case).with_context(|| format!("no single run of {case}"))?;
        out.push(stats_of(case, file, "coverage", 100.0 * c0, &outcome.rows));
        out.push(stats_of(
            case,
            file,
            "quality_ratio",
            100.0 * q0,
            &outcome.rows,
        ));
    }
    Ok(out)
}

/// Marks the ensemble section of `docs/reproduction.md`, which `--check` compares through
/// `docs/reproduction-ensemble.json` with tolerances instead of as text.
pub(crate) const BEGIN: &str = "<!-- ensemble statistics: --check compares them with tolerances, through docs/reproduction-ensemble.json -->";
/// The end of the ensemble section.
pub(crate) const END: &str = "<!-- end of ensemble statistics -->";

/// The Markdown section of the ensembles.
pub(crate) fn ensemble_section(stats: &[Stats]) -> String {
    let t = TOLERANCE_PP;
    let mut md = String::new();
    md.push_str("## Section 5.2 as ensembles of perturbed starts\n\n");
    md.push_str("The Section 5.2 runs are sensitive to rounding: versions of this code whose `H` agreed to 1e-9 for\n");
    md.push_str("hundreds of steps ended case 1 between 58.7 % and 68.7 %. So each case is also run from 32 starts,\n");
    md.push_str("every agent moved horizontally by at most 1e-9 m (seeds 1 to 32, `scenarios/studies/*-ensemble.toml`,\n");
    md.push_str("run with `gvcover sweep`'s machinery), and reported as the spread of the end values at 150 s beside the\n");
    md.push_str("single unperturbed run. These figures, not the single run's digits, are what the reproduction claims.\n\n");
    let _ = writeln!(
        md,
        "`cargo xtask reproduce --check` compares them with the committed `docs/reproduction-ensemble.json` within {} percentage points for the median, {} for the 10 % and 90 % quantiles and {} for the minimum and maximum: another sample of the same spread (a rounding-level change of the code) stays inside, a change of the dynamics does not.\n",
        t.median, t.quantile, t.extreme
    );
    md.push_str(BEGIN);
    md.push_str("\n\n| case | quantity | runs | unperturbed | median | 10–90 % | min | max |\n|---|---|---|---|---|---|---|---|\n");
    for s in stats {
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {:.2} % | {:.2} % | {:.2} – {:.2} % | {:.2} % | {:.2} % |",
            s.case,
            s.quantity.replace('_', " "),
            s.runs,
            s.unperturbed,
            s.median,
            s.p10,
            s.p90,
            s.min,
            s.max
        );
    }
    md.push('\n');
    md.push_str(END);
    md.push_str("\n\n");
    md
}

/// `text` with the ensemble section's body replaced by a marker.
pub(crate) fn mask(text: &str) -> String {
    match (text.find(BEGIN), text.find(END)) {
        (Some(b), Some(e)) if b < e => format!("{}{}", &text[..b], &text[e..]),
        _ => text.to_owned(),
    }
}

/// The statistics that moved by more than their tolerance, one line each.
pub(crate) fn compare(old: &[Stats], new: &[Stats], t: Tolerances) -> Vec<String> {
    let mut out = Vec::new();
    if old.len() != new.len() {
        out.push(format!(
            "{} ensemble statistics committed, {} computed",
            old.len(),
            new.len()
        ));
    }
    for n in new {
        let Some(o) = old
            .iter()
            .find(|o| o.case == n.case && o.quantity == n.quantity)
        else {
            out.push(format!("{} {}: not committed", n.case, n.quantity));
            continue;
        };
        if o.runs != n.runs || o.failed != n.failed {
            out.push(format!(
                "{} {}: {} runs ({} failed) committed, {} ({} failed) now",
                n.case, n.quantity, o.runs, o.failed, n.runs, n.failed
            ));
        }
        for (name, a, b, tol) in [
            ("median", o.median, n.median, t.median),
            ("10 % quantile", o.p10, n.p10, t.quantile),
            ("90 % quantile", o.p90, n.p90, t.quantile),
            ("minimum", o.min, n.min, t.extreme),
            ("maximum", o.max, n.max, t.extreme),
        ] {
            if !((a - b).abs() <= tol) {
                out.push(format!(
                    "{} {}: the {name} moved from {a:.2} % to {b:.2} % (tolerance {tol} points)",
                    n.case, n.quantity
                ));
            }
        }
    }
    out
}

/// The calibration sweep files, their committed results, and the paper's end coverage.
const CALIBRATION: [(&str, &str, f64); 3] = [
    (
        "calibration-5.2-case1",
        "scenarios/studies/calibration/case1",
        91.96,
    ),
    (
        "calibration-5.2-case2",
        "scenarios/studies/calibration/case2",
        94.96,
    ),
    (
        "calibration-5.2-case3",
        "scenarios/studies/calibration/case3",
        90.31,
    ),
];

/// One parameter set of the calibration study, with the three cases' end coverage.
struct Point {
    params: serde_json::Map<String, serde_json::Value>,
    coverage: [f64; 3],
}

impl Point {
    /// Mean absolute distance from the paper's three numbers, percentage points.
    fn distance(&self) -> f64 {
        let d: f64 = (0..3)
            .map(|k| (self.coverage[k] - CALIBRATION[k].2).abs())
            .sum();
        d / 3.0
    }

    fn get(&self, field: &str) -> String {
        self.params
            .get(field)
            .map_or("–".to_owned(), ToString::to_string)
    }
}

/// Shading for a heat-map cell: darker is nearer the paper.
fn shade(d: f64) -> &'static str {
    match d {
        d if d < 2.0 => "█",
        d if d < 5.0 => "▓",
        d if d < 10.0 => "▒",
        d if d < 20.0 => "░",
        _ => "·",
    }
}

/// The calibration section, from the committed results (empty if they are absent).
pub(crate) fn calibration_section(root: &Path) -> Result<String> {
    let mut by_case = Vec::new();
    for (_, dir, _) in CALIBRATION {
        let path = root.join(dir).join("results.jsonl");
        if !path.exists() {
            return Ok(String::new());
        }
        let rows = read_rows(&path).map_err(|e| anyhow::anyhow!("{e}"))?;
        by_case.push(rows);
    }
    let mut points = Vec::new();
    for r in &by_case[0] {
        let mut coverage = [f64::NAN; 3];
        let mut complete = true;
        for (k, rows) in by_case.iter().enumerate() {
            match rows
                .iter()
                .find(|o| o.run_id == r.run_id)
                .and_then(|o| o.coverage)
            {
                Some(c) => coverage[k] = 100.0 * c,
                None => complete = false,
            }
        }
        if complete {
            points.push(Point {
                params: r.params.clone(),
                coverage,
            });
        }
    }
    points.sort_by(|a, b| a.distance().total_cmp(&b.distance()));
    let mut md = String::new();
    md.push_str("## Calibration study: which unstated values would give the paper's numbers? (a hypothesis)\n\n");
    md.push_str("The paper gives the end coverage of Section 5.2 cases 1–3 at 150 s (91.96, 94.96 and 90.31 %) but not\n");
    md.push_str("the zoom, pan and tilt gains, the initial half field of view δ or the uncertainties r^q = r^z. A sweep\n");
    md.push_str("over them (`scenarios/studies/calibration-5.2-case*.toml`, the same grid for each case) shows which\n");
    md.push_str("values come nearest. The Gaussian's Σ matters only to case 4, for which the paper gives no\n");
    md.push_str("percentage, so it is not part of this grid. This is a hypothesis about the paper's setup, not our\n");
    md.push_str("default: the scenario files keep the public code's values, and every single run is subject to the\n");
    md.push_str("rounding sensitivity shown above. The results are precomputed and committed in\n");
    md.push_str("`scenarios/studies/calibration/case*/` (rerun with the commands in `docs/studies.md`).\n\n");
    let _ = writeln!(
        md,
        "{} parameter sets; the nearest ten, by the mean distance from the paper's three numbers:\n",
        points.len()
    );
    md.push_str("| zoom gain | pan = tilt gain | initial δ (deg) | r^q = r^z (m) | case 1 | case 2 | case 3 | mean distance (points) |\n|---|---|---|---|---|---|---|---|\n");
    for p in points.iter().take(10) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.2} % | {:.2} % | {:.2} % | {:.2} |",
            p.get("control.gains.zoom"),
            p.get("control.gains.pan"),
            p.get("agents[*].half_fov_deg"),
            p.get("uncertainty.horizontal"),
            p.coverage[0],
            p.coverage[1],
            p.coverage[2],
            p.distance()
        );
    }
    // Heat map: zoom gain against initial δ, each cell the best over the other values.
    let mut zooms: Vec<String> = points.iter().map(|p| p.get("control.gains.zoom")).collect();
    let mut deltas: Vec<String> = points
        .iter()
        .map(|p| p.get("agents[*].half_fov_deg"))
        .collect();
    let key = |s: &String| s.parse::<f64>().unwrap_or(f64::NAN);
    zooms.sort_by(|a, b| key(a).total_cmp(&key(b)));
    zooms.dedup();
    deltas.sort_by(|a, b| key(a).total_cmp(&key(b)));
    deltas.dedup();
    md.push_str("\nHeat map of the mean distance from the paper (percentage points; each cell the nearest over the pan and\n");
    md.push_str("tilt gains and r^q = r^z; █ < 2, ▓ < 5, ▒ < 10, ░ < 20, · ≥ 20):\n\n");
    let _ = write!(md, "| zoom gain \\ initial δ |");
    for d in &deltas {
        let _ = write!(md, " {d}° |");
    }
    md.push_str("\n|---|");
    for _ in &deltas {
        md.push_str("---|");
    }
    md.push('\n');
    for z in &zooms {
        let _ = write!(md, "| {z} |");
        for d in &deltas {
            let best = points
                .iter()
                .filter(|p| {
                    &p.get("control.gains.zoom") == z && &p.get("agents[*].half_fov_deg") == d
                })
                .map(Point::distance)
                .fold(f64::INFINITY, f64::min);
            let _ = write!(md, " {} {best:.1} |", shade(best));
        }
        md.push('\n');
    }
    md.push('\n');
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(median: f64) -> Stats {
        Stats {
            case: "c".into(),
            sweep: "s".into(),
            quantity: "coverage".into(),
            runs: 32,
            failed: 0,
            unperturbed: 60.0,
            median,
            p10: median - 4.0,
            p90: median + 4.0,
            min: median - 8.0,
            max: median + 8.0,
        }
    }

    #[test]
    fn rounding_level_moves_pass_and_real_changes_fail() {
        let old = vec![stats(62.0)];
        assert!(compare(&old, &[stats(62.0)], TOLERANCE_PP).is_empty());
        assert!(compare(&old, &[stats(63.4)], TOLERANCE_PP).is_empty());
        let moved = compare(&old, &[stats(70.0)], TOLERANCE_PP);
        assert!(moved.iter().any(|m| m.contains("median")), "{moved:?}");
        let nan = compare(&old, &[stats(f64::NAN)], TOLERANCE_PP);
        assert!(!nan.is_empty());
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v: Vec<f64> = (0..=10).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.5), 5.0);
        assert!((quantile(&v, 0.1) - 1.0).abs() < 1e-12);
        assert_eq!(quantile(&[1.0, 2.0], 0.5), 1.5);
    }

    #[test]
    fn mask_hides_only_the_ensemble_table() {
        let a = format!("x\n{BEGIN}\n| 1 |\n{END}\ny");
        let b = format!("x\n{BEGIN}\n| 2 |\n{END}\ny");
        assert_eq!(mask(&a), mask(&b));
        assert_ne!(mask(&a), mask(&format!("z\n{BEGIN}\n| 1 |\n{END}\ny")));
    }
}
