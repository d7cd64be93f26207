//! `DIR/figures/`: the figures of one run, drawn with `gvcover-plot` (`gvcover run`, `gvcover
//! plot`).
//!
//! - `partition.png`: the partition at the start and at the end;
//! - `paths.png`: the end state with the paths travelled;
//! - `coverage.png`: coverage and quality ratio against time;
//! - `h.png`: `H` against time;
//! - `3d.png`: an oblique 3-D view of the end state.
//!
//! Every title carries the time and the coverage. Swarms of more than [`FULL_FIGURES_AGENTS`]
//! agents get the partition and the two charts only (the paths and the 3-D view of thousands of
//! agents are unreadable and cost more than the run's other outputs).

use std::path::{Path, PathBuf};

use gvcover_geometry::Coord;
use gvcover_plot::{
    Series, Style, line_chart, partition_figure_with_ids, partition_pair_with_ids, view_3d,
};
use thiserror::Error;

use crate::replay::Ends;
use crate::rundir::RunData;

/// The most agents for which the paths figure and the 3-D view are drawn.
pub const FULL_FIGURES_AGENTS: usize = 2_000;

/// The most points per path or series drawn (longer ones are thinned evenly).
const MAX_POINTS: usize = 4_000;

/// Why a figure could not be drawn.
#[derive(Debug, Error)]
pub enum FigureError {
    /// The figures directory could not be made. Remedy: check the path and permissions.
    #[error("{}: cannot create the directory", path.display())]
    Io {
        /// The directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A figure could not be drawn or written.
    #[error("{}: cannot draw", path.display())]
    Plot {
        /// The figure.
        path: PathBuf,
        /// What failed.
        #[source]
        source: gvcover_plot::PlotError,
    },
}

/// `t = T s, coverage C %`.
fn when(t_s: f64, coverage: f64) -> String {
    format!("t = {t_s} s, coverage {:.2} %", 100.0 * coverage)
}

/// Every `step`-th of `n` indices and the last, for at most [`MAX_POINTS`].
fn thin(n: usize) -> impl Iterator<Item = usize> {
    let step = n.div_ceil(MAX_POINTS).max(1);
    (0..n)
        .step_by(step)
        .chain((n > 0 && !(n - 1).is_multiple_of(step)).then(|| n - 1))
}

/// `", agents 1, 4 failed"` for the agents out of the partition at step `k`; empty
/// without failures.
fn failed_note(run: &RunData, k: usize) -> String {
    let failed: Vec<String> = run.failed_by(k).iter().map(usize::to_string).collect();
    match failed.len() {
        0 => String::new(),
        1 => format!(", agent {} failed", failed[0]),
        _ => format!(", agents {} failed", failed.join(", ")),
    }
}

/// Draws the figures of `run` into `dir` (created if missing); returns the files written.
pub fn write_figures(run: &RunData, ends: &Ends, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    std::fs::create_dir_all(dir).map_err(|source| FigureError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let s = &run.scenario;
    let name = s.name();
    let region = s.region();
    let last = run.trajectory.steps().saturating_sub(1);
    let (t0, t1) = (
        run.trajectory.time(0).unwrap_or(0.0),
        run.trajectory.time(last).unwrap_or(0.0),
    );
    let (start_swarm, end_swarm) = (run.swarm_at(0), run.swarm_at(last));
    // The agents keep their scenario numbers and colours when some have failed.
    let (start_ids, end_ids) = (run.alive_at(0), run.alive_at(last));
    let style = Style::default();
    let mut written = Vec::new();
    let mut save = |file: &str, draw: &dyn Fn(&Path) -> Result<(), gvcover_plot::PlotError>| {
        let path = dir.join(file);
        draw(&path).map_err(|source| FigureError::Plot {
            path: path.clone(),
            source,
        })?;
        written.push(path);
        Ok::<(), FigureError>(())
    };
    let start_title = format!("{name} start: {}", when(t0, ends.start.coverage));
    let end_title = format!(
        "{name} end: {}{}",
        when(t1, ends.end.coverage),
        failed_note(run, last)
    );
    save("partition.png", &|p| {
        partition_pair_with_ids(
            p,
            [&start_title, &end_title],
            [
                (region, &start_swarm, &ends.start),
                (region, &end_swarm, &ends.end),
            ],
            [&start_ids, &end_ids],
            &Style {
                width: 2 * style.width,
                ..style
            },
        )
    })?;
    let chart = Style {
        height: style.height / 2,
        ..style
    };
    let rows: Vec<usize> = thin(run.series.len()).collect();
    let series = |f: &dyn Fn(&crate::rundir::SeriesRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|&k| (run.series[k].t_s, f(&run.series[k])))
            .collect()
    };
    let final_row = run.series.last().copied();
    let final_text = final_row.map_or_else(String::new, |r| when(r.t_s, r.coverage));
    save("coverage.png", &|p| {
        line_chart(
            p,
            &format!("{name}: coverage and quality ratio ({final_text})"),
            "t (s)",
            "%",
            &[
                Series {
                    name: "coverage".into(),
                    points: series(&|r| 100.0 * r.coverage),
                },
                Series {
                    name: "quality ratio".into(),
                    points: series(&|r| 100.0 * r.quality_ratio),
                },
            ],
            &chart,
        )
    })?;
    save("h.png", &|p| {
        line_chart(
            p,
            &format!(
                "{name}: objective H = {:.6} ({final_text})",
                final_row.map_or(0.0, |r| r.h)
            ),
            "t (s)",
            "H",
            &[Series {
                name: "H".into(),
                points: series(&|r| r.h),
            }],
            &chart,
        )
    })?;
    if s.swarm().len() <= FULL_FIGURES_AGENTS {
        let steps: Vec<usize> = thin(run.trajectory.steps()).collect();
        // The end figure's agents are those still in the partition (`end_swarm`).
        let paths: Vec<Vec<Coord<f64>>> = end_ids
            .iter()
            .map(|&i| {
                steps
                    .iter()
                    .filter_map(|&k| run.trajectory.state(k, i))
                    .filter_map(|st| match st[..] {
                        [x, y, ..] => Some(Coord { x, y }),
                        _ => None,
                    })
                    .collect()
            })
            .collect();
        save("paths.png", &|p| {
            partition_figure_with_ids(
                p,
                &format!("{name}: paths travelled ({})", when(t1, ends.end.coverage)),
                region,
                &end_swarm,
                &ends.end,
                Some(&paths),
                &end_ids,
                &style,
            )
        })?;
        save("3d.png", &|p| {
            view_3d(
                p,
                &format!("{name}: 3-D view, {}", when(t1, ends.end.coverage)),
                region,
                &end_swarm,
                &ends.end,
                &style,
            )
        })?;
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_keeps_the_last_point_and_at_most_the_budget() {
        let v: Vec<usize> = thin(10).collect();
        assert_eq!(v, (0..10).collect::<Vec<_>>());
        let v: Vec<usize> = thin(10_001).collect();
        assert!(v.len() <= MAX_POINTS + 1, "{}", v.len());
        assert_eq!(v.last(), Some(&10_000));
        assert_eq!(thin(0).count(), 0);
    }
}
