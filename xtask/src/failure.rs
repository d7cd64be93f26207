//! `cargo xtask failure-figure`: the PTZ manuscript's failure case (`scenarios/failure-square.toml`)
//! run to its end, drawn in `docs/figures/`:
//!
//! - `failure-square-partition.png`: the partition of the six agents when two fail, and that of
//!   the four survivors at the end (the titles name the failed agents, who are no longer drawn,
//!   and the survivors' scenario indices);
//! - `failure-square-series.png`: coverage and quality ratio against time around the failure.

use std::path::Path;

use anyhow::{Result, anyhow};
use gvcover_plot::{Series, Style, line_chart, partition_pair_with_ids};
use gvcover_runner::failure::subset;
use gvcover_runner::{Scenario, Swarm, evaluate};

use crate::figures::swarm_at;
use crate::reproduce::{Job, run_job};

pub(crate) fn failure_figure(root: &Path) -> Result<()> {
    let file = "scenarios/failure-square.toml";
    let scenario = Scenario::load(&root.join(file)).map_err(|e| anyhow!("{e}"))?;
    let job = Job {
        id: "failure-square".into(),
        scenario,
        file: file.into(),
    };
    let o = run_job(root, &job)?;
    let s = &o.scenario;
    let event = s
        .events()
        .first()
        .ok_or_else(|| anyhow!("{file}: no [[events]]"))?;
    let k = usize::try_from(event.step)?;
    let failed: Vec<String> = event.agents.iter().map(usize::to_string).collect();
    let alive: Vec<usize> = (0..s.swarm().len())
        .filter(|i| !event.agents.contains(i))
        .collect();
    let before = swarm_at(&o, k);
    let last = o.paths.first().map_or(0, |p| p.len().saturating_sub(1));
    let after = subset(&swarm_at(&o, last), &alive);
    let eval = |swarm: &Swarm| evaluate(&s.with_swarm(swarm.clone())).map_err(|e| anyhow!("{e}"));
    let (e_before, e_after) = (eval(&before)?, eval(&after)?);
    let dir = root.join("docs/figures");
    let style = Style::default();
    let t_fail = o.series.get(k).map_or(event.at_s, |r| r[0]);
    let all: Vec<usize> = (0..s.swarm().len()).collect();
    partition_pair_with_ids(
        &dir.join("failure-square-partition.png"),
        [
            &format!("t = {t_fail:.0} s: agents {} fail", failed.join(" and ")),
            &format!(
                "t = {} s: the survivors ({} failed)",
                o.summary.t_s,
                failed.join(" and ")
            ),
        ],
        [
            (s.region(), &before, &e_before),
            (s.region(), &after, &e_after),
        ],
        [&all, &alive],
        &Style {
            width: 2 * style.width,
            ..style
        },
    )?;
    let series = |col: usize| o.series.iter().map(|r| (r[0], 100.0 * r[col])).collect();
    line_chart(
        &dir.join("failure-square-series.png"),
        &format!(
            "failure-square: agents {} fail at {t_fail:.0} s",
            failed.join(" and ")
        ),
        "t (s)",
        "%",
        &[
            Series {
                name: "coverage".into(),
                points: series(2),
            },
            Series {
                name: "quality ratio".into(),
                points: series(3),
            },
        ],
        &Style {
            height: style.height / 2,
            ..style
        },
    )?;
    eprintln!(
        "failure-square: coverage {:.2} % before the failure, {:.2} % just after, {:.2} % at {} s",
        100.0 * o.series.get(k).map_or(f64::NAN, |r| r[2]),
        100.0 * o.series.get(k + 1).map_or(f64::NAN, |r| r[2]),
        100.0 * o.summary.coverage,
        o.summary.t_s
    );
    Ok(())
}
