//! The figure of docs/missions.md: a run's final partition over the field, with the paths flown,
//! axes in metres (bottom, left) and degrees (top, right).
//!
//! `cargo run -p gvcover-runner --example mission_figure -- RUN_DIR OUT.png`

use std::path::PathBuf;

use anyhow::{Context, bail};
use gvcover_geometry::Coord;
use gvcover_plot::{DegreeAxes, Style, partition_figure_geo};
use gvcover_runner::{Scenario, evaluate};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [run, out] = args.as_slice() else {
        bail!("usage: mission_figure RUN_DIR OUT.png");
    };
    let run = PathBuf::from(run);
    let scenario = Scenario::load(&run.join("final.toml"))?;
    let frame = *scenario
        .geo_frame()
        .context("the run's scenario has no geographic frame")?;
    let evaluation = evaluate(&scenario)?;
    let csv = std::fs::read_to_string(run.join("trajectory.csv"))?;
    let mut paths: Vec<Vec<Coord<f64>>> = vec![Vec::new(); scenario.swarm().len()];
    for line in csv.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .take(4)
            .map(str::parse)
            .collect::<Result<_, _>>()?;
        if let Some(p) = paths.get_mut(f[1] as usize) {
            p.push(Coord { x: f[2], y: f[3] });
        }
    }
    let [lon0, lat0] = frame.origin_lonlat();
    let east = frame.to_lonlat(Coord { x: 100.0, y: 0.0 });
    let north = frame.to_lonlat(Coord { x: 0.0, y: 100.0 });
    let degrees = DegreeAxes {
        lon0_deg: lon0,
        lat0_deg: lat0,
        deg_per_m_east: (east[0] - lon0) / 100.0,
        deg_per_m_north: (north[1] - lat0) / 100.0,
    };
    let title = format!(
        "{}: t = end, coverage {:.1} %",
        scenario.name(),
        100.0 * evaluation.coverage
    );
    partition_figure_geo(
        out.as_ref(),
        &title,
        scenario.region(),
        scenario.swarm(),
        &evaluation,
        Some(&paths),
        degrees,
        &Style::default(),
    )?;
    Ok(())
}
