//! `cargo xtask collide-figure`: the smallest gaps between uncertainty disks over the shipped
//! noisy crowded run with failures (`scenarios/crowded-fail-noise.toml`), drawn as
//! `docs/figures/crowded-fail-noise-clearance.png`: between the true disks of live agents,
//! between live and failed agents' true disks (after the failure), and between the disks the
//! planner sees (about the estimates), which noise alone can make overlap.

use std::path::Path;

use anyhow::{Result, anyhow};
use gvcover_geometry::Coord;
use gvcover_plot::{Series, Style, line_chart};
use gvcover_runner::{Scenario, Simulation, Swarm};

/// Centres and radii of a disk swarm's uncertainty disks.
fn disks(swarm: &Swarm) -> Vec<(Coord<f64>, f64)> {
    match swarm {
        Swarm::Disk { agents, .. } => agents.iter().map(|a| (a.q, a.uncertainty_m)).collect(),
        Swarm::Ptz { agents, .. } => agents
            .iter()
            .map(|a| (a.pose.q, a.uncertainty.horizontal_m))
            .collect(),
    }
}

/// The smallest gap `|c_i − c_j| − r_i − r_j` over the pairs `(i, j)` that `pair` accepts, `None`
/// when it accepts none.
fn smallest_gap(d: &[(Coord<f64>, f64)], pair: impl Fn(usize, usize) -> bool) -> Option<f64> {
    let mut out: Option<f64> = None;
    for i in 0..d.len() {
        for j in i + 1..d.len() {
            if pair(i, j) {
                let g = (d[j].0.x - d[i].0.x).hypot(d[j].0.y - d[i].0.y) - d[i].1 - d[j].1;
                out = Some(out.map_or(g, |o| o.min(g)));
            }
        }
    }
    out
}

pub(crate) fn collide_figure(root: &Path) -> Result<()> {
    let file = "scenarios/crowded-fail-noise.toml";
    let scenario = Scenario::load(&root.join(file)).map_err(|e| anyhow!("{e}"))?;
    let mut sim = Simulation::new(&scenario).map_err(|e| anyhow!("{e}"))?;
    let (mut live, mut failed, mut seen) = (Vec::new(), Vec::new(), Vec::new());
    let mut record = |sim: &Simulation| {
        let t = sim.time_s();
        let all = disks(&sim.all_agents());
        let dead: Vec<usize> = sim.failed().iter().map(|f| f.agent).collect();
        let alive = |i: usize| !dead.contains(&i);
        if let Some(g) = smallest_gap(&all, |i, j| alive(i) && alive(j)) {
            live.push((t, 1e3 * g));
        }
        if let Some(g) = smallest_gap(&all, |i, j| alive(i) != alive(j)) {
            failed.push((t, 1e3 * g));
        }
        if let Some(g) = smallest_gap(&disks(sim.estimate()), |_, _| true) {
            seen.push((t, 1e3 * g));
        }
    };
    record(&sim);
    for _ in 0..sim.steps_planned() {
        sim.step().map_err(|e| anyhow!("{e}"))?;
        record(&sim);
    }
    let low = |s: &[(f64, f64)]| s.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    eprintln!(
        "crowded-fail-noise: smallest gap {:.3} mm between live true disks, {:.3} mm between live \
         and failed true disks, {:.3} mm between the disks the planner sees",
        low(&live),
        low(&failed),
        low(&seen)
    );
    line_chart(
        &root.join("docs/figures/crowded-fail-noise-clearance.png"),
        "crowded-fail-noise: uniform noise, agents 10, 11, 14, 15 fail at 2 s",
        "t (s)",
        "smallest gap between disks (mm)",
        &[
            Series {
                name: "true disks, live agents".into(),
                points: live,
            },
            Series {
                name: "true disks, live and failed agents".into(),
                points: failed,
            },
            Series {
                name: "disks about the estimates (what the planner sees)".into(),
                points: seen,
            },
        ],
        &Style::default(),
    )?;
    Ok(())
}
