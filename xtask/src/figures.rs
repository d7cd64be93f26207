//! The figure set of `cargo xtask reproduce`, in `docs/figures/`.
//!
//! Per run: the partition at the start and at the end (`ID-partition.png`), the end state with
//! the paths travelled (`ID-paths.png`), coverage and quality ratio against time (`ID-series.png`),
//! `H` against time (`ID-h.png`), positions against time (`ID-positions.png`) and a 3-D view of the
//! end state (`ID-3d.png`). Also the Voronoi vs GV pair of Fig. 2, the hyperbolic boundaries of
//! Fig. 3, and an animation of Section 5.2 case 1.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, anyhow};
use gvcover_geometry::Coord;
use gvcover_partition::Evaluation;
use gvcover_plot::{
    Series, Style, animation, hyperbola_panels, line_chart, partition_figure, partition_pair,
    view_3d,
};
use gvcover_runner::{Scenario, Swarm, evaluate};
use rayon::prelude::*;

use crate::reproduce::Outcome;

/// Frames in the animation.
const ANIMATION_FRAMES: usize = 40;

/// The swarm of `scenario` with the states of trajectory row `k` of every agent.
pub(crate) fn swarm_at(o: &Outcome, k: usize) -> Swarm {
    let mut swarm = o.scenario.swarm().clone();
    match &mut swarm {
        Swarm::Ptz { agents, .. } => {
            for (a, path) in agents.iter_mut().zip(&o.paths) {
                if let Some(r) = path.get(k) {
                    a.pose.q = Coord { x: r[1], y: r[2] };
                    a.pose.z_m = r[3];
                    a.pose.pan_rad = r[4].to_radians();
                    a.pose.tilt_rad = r[5].to_radians();
                    a.pose.half_fov_rad = r[6].to_radians();
                }
            }
        }
        Swarm::Disk { agents, .. } => {
            for (a, path) in agents.iter_mut().zip(&o.paths) {
                if let Some(r) = path.get(k) {
                    a.q = Coord { x: r[1], y: r[2] };
                }
            }
        }
    }
    swarm
}

fn evaluate_swarm(s: &Scenario, swarm: Swarm) -> Result<(Swarm, Evaluation)> {
    let e = evaluate(&s.with_swarm(swarm.clone())).map_err(|e| anyhow!("{e}"))?;
    Ok((swarm, e))
}

fn run_figures(dir: &Path, o: &Outcome, style: &Style) -> Result<()> {
    let s = &o.scenario;
    let last = o.paths.first().map_or(0, |p| p.len().saturating_sub(1));
    let (start_swarm, start) = evaluate_swarm(s, swarm_at(o, 0))?;
    let (end_swarm, end) = evaluate_swarm(s, swarm_at(o, last))?;
    let region = s.region();
    let f = |name: &str| dir.join(format!("{}-{name}", o.id));
    let wide = Style {
        width: 2 * style.width,
        ..*style
    };
    partition_pair(
        &f("partition.png"),
        ["start (t = 0 s)", &format!("end (t = {} s)", o.summary.t_s)],
        [(region, &start_swarm, &start), (region, &end_swarm, &end)],
        &wide,
    )?;
    let paths: Vec<Vec<Coord<f64>>> = o
        .paths
        .iter()
        .map(|p| p.iter().map(|r| Coord { x: r[1], y: r[2] }).collect())
        .collect();
    partition_figure(
        &f("paths.png"),
        &format!("{}: paths travelled", o.id),
        region,
        &end_swarm,
        &end,
        Some(&paths),
        style,
    )?;
    let series = |col: usize, scale: f64| {
        o.series
            .iter()
            .map(|r| (r[0], scale * r[col]))
            .collect::<Vec<_>>()
    };
    let chart = Style {
        height: style.height / 2,
        ..*style
    };
    line_chart(
        &f("series.png"),
        &format!("{}: coverage and quality ratio", o.id),
        "t (s)",
        "%",
        &[
            Series {
                name: "coverage".into(),
                points: series(2, 100.0),
            },
            Series {
                name: "quality ratio".into(),
                points: series(3, 100.0),
            },
        ],
        &chart,
    )?;
    line_chart(
        &f("h.png"),
        &format!("{}: objective H", o.id),
        "t (s)",
        "H",
        &[Series {
            name: "H".into(),
            points: series(1, 1.0),
        }],
        &chart,
    )?;
    let mut positions = Vec::new();
    let ptz = matches!(s.swarm(), Swarm::Ptz { .. });
    for (i, p) in o.paths.iter().enumerate() {
        let coords: &[(usize, &str)] = if ptz {
            &[(1, "x"), (2, "y"), (3, "z")]
        } else {
            &[(1, "x"), (2, "y")]
        };
        for &(c, name) in coords {
            positions.push(Series {
                name: format!("{name}{}", i + 1),
                points: p.iter().map(|r| (r[0], r[c])).collect(),
            });
        }
    }
    line_chart(
        &f("positions.png"),
        &format!("{}: positions", o.id),
        "t (s)",
        "m",
        &positions,
        &chart,
    )?;
    view_3d(
        &f("3d.png"),
        &format!("{}: end state", o.id),
        region,
        &end_swarm,
        &end,
        style,
    )?;
    if o.summary.vehicle.is_some() {
        let errors: Vec<Series> = o
            .paths
            .iter()
            .enumerate()
            .map(|(i, p)| Series {
                name: format!("UAV {}", i + 1),
                points: p
                    .iter()
                    .map(|r| (r[0], 1e3 * (r[7] * r[7] + r[8] * r[8] + r[9] * r[9]).sqrt()))
                    .collect(),
            })
            .collect();
        line_chart(
            &f("errors.png"),
            &format!("{}: position error |actual − reference|", o.id),
            "t (s)",
            "mm",
            &errors,
            &chart,
        )?;
    }
    Ok(())
}

/// The animation of one run: `ANIMATION_FRAMES` frames evenly spread over its trajectory.
fn animate(dir: &Path, o: &Outcome, style: &Style) -> Result<()> {
    let n = o.paths.first().map_or(0, Vec::len);
    if n == 0 {
        return Ok(());
    }
    let picks: Vec<usize> = (0..ANIMATION_FRAMES)
        .map(|k| k * (n - 1) / (ANIMATION_FRAMES - 1))
        .collect();
    let frames = picks
        .par_iter()
        .map(|&k| evaluate_swarm(&o.scenario, swarm_at(o, k)))
        .collect::<Result<Vec<_>>>()?;
    animation(
        &dir.join(format!("{}.gif", o.id)),
        &o.id,
        o.scenario.region(),
        &frames,
        150,
        style,
    )?;
    Ok(())
}

/// Fig. 2: the same swarm with Voronoi and with GV cells (Section 5.1 case 4, near start, r^u = 0.2).
fn fig2(root: &Path, dir: &Path, style: &Style) -> Result<()> {
    let gv = Scenario::load(&root.join("scenarios/paper/5.1-case4-near-gv-r0.2.toml"))
        .map_err(|e| anyhow!("{e}"))?;
    let vor = Scenario::load(&root.join("scenarios/paper/5.1-case4-near-voronoi.toml"))
        .map_err(|e| anyhow!("{e}"))?;
    let (eg, ev) = (
        evaluate(&gv).map_err(|e| anyhow!("{e}"))?,
        evaluate(&vor).map_err(|e| anyhow!("{e}"))?,
    );
    partition_pair(
        &dir.join("fig2-voronoi-vs-gv.png"),
        ["Voronoi (r^u = 0)", "Guaranteed Voronoi (r^u = 0.2)"],
        [
            (vor.region(), vor.swarm(), &ev),
            (gv.region(), gv.swarm(), &eg),
        ],
        &Style {
            width: 2 * style.width,
            ..*style
        },
    )?;
    Ok(())
}

/// Section 5.1 case 1 with GV and with AWGV cells (our own comparison, issue 20): the two
/// partitions side by side at the same start and at each run's end, and `H` of both over the run.
fn awgv_vs_gv(dir: &Path, outcomes: &BTreeMap<String, Outcome>, style: &Style) -> Result<()> {
    let (Some(gv), Some(aw)) = (
        outcomes.get("5.1-case1-square"),
        outcomes.get("5.1-case1-square-awgv"),
    ) else {
        return Ok(());
    };
    let wide = Style {
        width: 2 * style.width,
        ..*style
    };
    for (name, at_end) in [("start", false), ("end", true)] {
        let k = |o: &Outcome| {
            if at_end {
                o.paths.first().map_or(0, |p| p.len().saturating_sub(1))
            } else {
                0
            }
        };
        let (gs, ge) = evaluate_swarm(&gv.scenario, swarm_at(gv, k(gv)))?;
        let (as_, ae) = evaluate_swarm(&aw.scenario, swarm_at(aw, k(aw)))?;
        let t = if at_end {
            format!("t = {} s", gv.summary.t_s)
        } else {
            "t = 0 s".to_owned()
        };
        partition_pair(
            &dir.join(format!("awgv-vs-gv-{name}.png")),
            [&format!("GV, {t}"), &format!("AWGV, {t}")],
            [
                (gv.scenario.region(), &gs, &ge),
                (aw.scenario.region(), &as_, &ae),
            ],
            &wide,
        )?;
    }
    let h = |o: &Outcome| o.series.iter().map(|r| (r[0], r[1])).collect::<Vec<_>>();
    line_chart(
        &dir.join("awgv-vs-gv-h.png"),
        "5.1 case 1: H with GV and with AWGV cells",
        "t (s)",
        "H",
        &[
            Series {
                name: "GV".into(),
                points: h(gv),
            },
            Series {
                name: "AWGV".into(),
                points: h(aw),
            },
        ],
        &Style {
            height: style.height / 2,
            ..*style
        },
    )?;
    Ok(())
}

/// Draws every figure.
pub(crate) fn all(root: &Path, outcomes: &BTreeMap<String, Outcome>) -> Result<()> {
    let dir = root.join("docs/figures");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let style = Style::default();
    let list: Vec<&Outcome> = outcomes.values().collect();
    list.par_iter()
        .map(|o| run_figures(&dir, o, &style).with_context(|| format!("figures of {}", o.id)))
        .collect::<Result<Vec<()>>>()?;
    fig2(root, &dir, &style)?;
    awgv_vs_gv(&dir, outcomes, &style)?;
    hyperbola_panels(
        &dir.join("fig3-hyperbolas.png"),
        &[
            (1.0, 0.0),
            (1.0, 0.3),
            (1.0, 0.6),
            (1.0, 0.9),
            (2.0, 0.3),
            (2.0, 0.9),
            (2.0, 1.5),
            (2.0, 1.9),
        ],
        &Style {
            width: 2 * style.width,
            ..style
        },
    )?;
    if let Some(o) = outcomes.get("5.2-case1-square") {
        animate(
            &dir,
            o,
            &Style {
                width: style.width / 2,
                height: style.height / 2,
            },
        )?;
    }
    Ok(())
}
