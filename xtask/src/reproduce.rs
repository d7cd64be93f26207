//! `cargo xtask reproduce`: run every scenario of `scenarios/paper/`, and the sensitivity variants,
//! and write `docs/reproduction.md`, `docs/reproduction.json` and the figures in `docs/figures/`.
//!
//! Everything written is a deterministic function of the scenario files (no wall times, no paths
//! of the machine), so `--check` can regenerate the tables in memory and compare them with the
//! committed ones.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

use anyhow::{Context, Result, bail};
use gvcover_runner::output::write_file;
use gvcover_runner::{RunOptions, RunSummary, Scenario, Swarm, run};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use crate::paper::{CLAIMS, REPORTED};

/// What the command was asked to do.
pub(crate) struct Options {
    /// Compare the regenerated tables with the committed ones instead of writing them.
    pub(crate) check: bool,
    /// Skip the figures (tables only).
    pub(crate) no_figures: bool,
}

/// One run to make: an id, the scenario, and the sensitivity parameter it varies (if any).
pub(crate) struct Job {
    pub(crate) id: String,
    pub(crate) scenario: Scenario,
    /// The file it comes from, relative to the workspace root.
    pub(crate) file: String,
}

/// What one run gave.
pub(crate) struct Outcome {
    pub(crate) id: String,
    pub(crate) file: String,
    pub(crate) scenario: Scenario,
    pub(crate) summary: RunSummary,
    /// `t, H, coverage, quality_ratio` per step.
    pub(crate) series: Vec<[f64; 4]>,
    /// Per agent, the rows `t, x, y, z, pan_deg, tilt_deg, half_fov_deg, err_x, err_y, err_z` of
    /// its trajectory (NaN where a disk sensor or a kinematic run has no such value).
    pub(crate) paths: Vec<Vec<[f64; 10]>>,
}

/// One row of `docs/reproduction.json`.
#[derive(Debug, Serialize)]
struct Entry {
    id: &'static str,
    section: &'static str,
    case: &'static str,
    quantity: &'static str,
    unit: &'static str,
    paper: f64,
    ours: f64,
    scenario: String,
}

/// Rounds to `digits` decimals, so that the tables do not carry the last bits of a run.
fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

fn read_csv(path: &Path) -> Result<Vec<Vec<String>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect())
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or(f64::NAN)
}

/// Runs one job into `target/reproduce/ID`.
pub(crate) fn run_job(root: &Path, job: &Job) -> Result<Outcome> {
    let dir = root.join("target/reproduce").join(&job.id);
    let stop = AtomicBool::new(false);
    let summary = run(
        &job.scenario,
        &RunOptions {
            out_dir: dir.clone(),
            force: true,
        },
        &stop,
        &mut |_, _| (),
    )
    .with_context(|| format!("running {}", job.id))?;
    let series = read_csv(&dir.join("timeseries.csv"))?
        .iter()
        .map(|r| [num(&r[0]), num(&r[1]), num(&r[2]), num(&r[3])])
        .collect();
    let mut paths = vec![Vec::new(); job.scenario.swarm().len()];
    for r in read_csv(&dir.join("trajectory.csv"))? {
        let agent: usize = r[1].parse().context("trajectory.csv: agent index")?;
        if let Some(p) = paths.get_mut(agent) {
            let at = |k: usize| r.get(k).map_or(f64::NAN, |v| num(v));
            p.push([
                at(0),
                at(2),
                at(3),
                at(4),
                at(5),
                at(6),
                at(7),
                at(11),
                at(12),
                at(13),
            ]);
        }
    }
    Ok(Outcome {
        id: job.id.clone(),
        file: job.file.clone(),
        scenario: job.scenario.clone(),
        summary,
        series,
        paths,
    })
}

/// The scenario files of `scenarios/paper/`, sorted.
fn paper_jobs(root: &Path) -> Result<Vec<Job>> {
    let dir = root.join("scenarios/paper");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let scenario = Scenario::load(&path).map_err(|e| anyhow::anyhow!("{e}"))?;
            let id = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            Ok(Job {
                id,
                scenario,
                file: format!(
                    "scenarios/paper/{}",
                    path.file_name()
                        .map(|s| s.to_string_lossy())
                        .unwrap_or_default()
                ),
            })
        })
        .collect()
}

/// A sensitivity variant: `base` with `from` replaced by `to` in its text.
struct Variant {
    /// What is varied, for the table.
    parameter: &'static str,
    /// The value, as shown.
    value: String,
    base: &'static str,
    edits: Vec<(String, String)>,
}

/// The values the paper does not give, each over a plausible range
/// (`docs/model.md#7-values-the-paper-does-not-give-our-choices`).
fn variants() -> Vec<Variant> {
    let mut v = Vec::new();
    for r in ["0.0", "0.025", "0.05", "0.1"] {
        v.push(Variant {
            parameter: "uncertainty r^q = r^z (m)",
            value: r.to_owned(),
            base: "5.2-case1-square",
            edits: vec![
                ("horizontal = 0.05".into(), format!("horizontal = {r}")),
                ("vertical = 0.05".into(), format!("vertical = {r}")),
            ],
        });
    }
    for d in ["15.0", "20.0", "25.0", "30.0"] {
        v.push(Variant {
            parameter: "initial half field of view δ (deg)",
            value: d.to_owned(),
            base: "5.2-case1-square",
            edits: vec![("half_fov_deg = 20.0".into(), format!("half_fov_deg = {d}"))],
        });
    }
    for (s, shown) in [
        ("0.5", "0.5 I"),
        ("1.0", "I"),
        ("2.0", "2 I"),
        ("4.0", "4 I"),
    ] {
        v.push(Variant {
            parameter: "Gaussian covariance Σ (m², μ = [2.6, 2])",
            value: shown.to_owned(),
            base: "5.2-case4-gaussian-2.6-2",
            edits: vec![(
                "covariance = [[1.0, 0.0], [0.0, 1.0]]".into(),
                format!("covariance = [[{s}, 0.0], [0.0, {s}]]"),
            )],
        });
    }
    v
}

fn variant_jobs(root: &Path) -> Result<Vec<(Variant, Job)>> {
    variants()
        .into_iter()
        .enumerate()
        .map(|(k, var)| {
            let file = format!("scenarios/paper/{}.toml", var.base);
            let mut text = std::fs::read_to_string(root.join(&file))
                .with_context(|| format!("reading {file}"))?;
            for (from, to) in &var.edits {
                if !text.contains(from.as_str()) {
                    bail!("{file}: sensitivity edit {from:?} not found");
                }
                text = text.replace(from.as_str(), to);
            }
            let scenario =
                Scenario::parse(&text, file.as_ref()).map_err(|e| anyhow::anyhow!("{e}"))?;
            let id = format!("sensitivity-{k:02}");
            Ok((var, Job { id, scenario, file }))
        })
        .collect()
}

/// Runs jobs two at a time (or as rayon decides), with one progress bar.
fn run_all(root: &Path, jobs: &[&Job]) -> Result<Vec<Outcome>> {
    let bar = ProgressBar::with_draw_target(Some(jobs.len() as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("reproduce [{bar:30}] {pos}/{len} runs, {elapsed}: {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let running = Mutex::new(BTreeSet::<String>::new());
    let outcomes: Vec<Result<Outcome>> = jobs
        .par_iter()
        .map(|job| {
            if let Ok(mut r) = running.lock() {
                r.insert(job.id.clone());
                bar.set_message(r.iter().cloned().collect::<Vec<_>>().join(", "));
            }
            let out = run_job(root, job);
            if let Ok(mut r) = running.lock() {
                r.remove(&job.id);
                bar.set_message(r.iter().cloned().collect::<Vec<_>>().join(", "));
            }
            bar.inc(1);
            out
        })
        .collect();
    bar.finish_and_clear();
    outcomes.into_iter().collect()
}

/// Percent, as the paper writes them.
fn pct(v: f64) -> f64 {
    round(100.0 * v, 2)
}

/// The altitude range an outcome flew, and whether it stayed within the camera's limits.
fn altitude_range(o: &Outcome) -> Option<(f64, f64, bool)> {
    let Swarm::Ptz { camera, .. } = o.scenario.swarm() else {
        return None;
    };
    let zs = o.paths.iter().flatten().map(|r| r[3]);
    let (lo, hi) = zs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
        (lo.min(z), hi.max(z))
    });
    let l = camera.limits;
    Some((lo, hi, lo >= l.z_min_m && hi <= l.z_max_m))
}

/// How much `H` rose over the last tenth of the run, relative to its final value.
fn late_rise(o: &Outcome) -> f64 {
    let n = o.series.len();
    if n < 11 {
        return 0.0;
    }
    let last = o.series[n - 1][1];
    let before = o.series[n - 1 - (n - 1) / 10][1];
    if last > 0.0 {
        (last - before) / last
    } else {
        0.0
    }
}

/// The agents at the altitude cap `z_max − r^z` at the end.
fn at_cap(o: &Outcome) -> (usize, usize) {
    let Swarm::Ptz { camera, agents } = o.scenario.swarm() else {
        return (0, 0);
    };
    let cap = |i: usize| camera.limits.z_max_m - agents[i].uncertainty.vertical_m;
    let n = o
        .paths
        .iter()
        .enumerate()
        .filter(|(i, p)| p.last().is_some_and(|r| r[3] >= cap(*i) - 1e-9))
        .count();
    (n, agents.len())
}

/// The density at the first agent's starting ground position.
fn gaussian_at_start(o: &Outcome) -> f64 {
    let Some(first) = o.paths.first().and_then(|p| p.first()) else {
        return 0.0;
    };
    o.scenario.density().value(gvcover_geometry::Coord {
        x: first[1],
        y: first[2],
    })
}

/// The parameters of a scenario that matter to its result, one line.
fn parameters(s: &Scenario) -> String {
    let mut out = String::new();
    if let Some(c) = s.control() {
        let g = c.gains();
        let _ = write!(
            out,
            "law {}, dt {} s, {} s; gains xy {}",
            c.law().name(),
            c.dt_s(),
            c.duration_s(),
            g.xy
        );
        if matches!(s.swarm(), Swarm::Ptz { .. }) {
            let _ = write!(
                out,
                ", z {}, pan {}, tilt {}, zoom {}",
                g.z, g.pan, g.tilt, g.zoom
            );
        }
        out.push_str("; ");
    }
    match s.swarm() {
        Swarm::Ptz { camera, agents } => {
            let a = &agents[0];
            let l = camera.limits;
            let _ = write!(
                out,
                "{} PTZ agents, z ∈ [{}, {}] m, |h| ≤ {:.0}°, δ ∈ [{:.0}°, {:.0}°], r^q = {} m, r^z = {} m, initial δ = {:.0}°, {:?} footprint, {:?} erosion",
                agents.len(),
                l.z_min_m,
                l.z_max_m,
                l.tilt_max_rad.to_degrees(),
                l.half_fov_min_rad.to_degrees(),
                l.half_fov_max_rad.to_degrees(),
                a.uncertainty.horizontal_m,
                a.uncertainty.vertical_m,
                a.pose.half_fov_rad.to_degrees(),
                camera.footprint,
                camera.erosion,
            );
        }
        Swarm::Disk { partition, agents } => {
            let radii: Vec<String> = agents
                .iter()
                .map(|a| format!("{}", a.uncertainty_m))
                .collect();
            let _ = write!(
                out,
                "{} disk agents, {:?} cells, r^u = [{}] m",
                agents.len(),
                partition,
                radii.join(", ")
            );
        }
    }
    match s.density() {
        gvcover_geometry::Density::Uniform => out.push_str("; uniform density"),
        gvcover_geometry::Density::Gaussian(g) => {
            let _ = write!(
                out,
                "; Gaussian density, μ = [{}, {}], Σ = {:?}",
                g.mean.x, g.mean.y, g.covariance
            );
        }
        gvcover_geometry::Density::Mixture(m) => {
            let _ = write!(out, "; mixture of {} Gaussians", m.components().len());
        }
        gvcover_geometry::Density::Raster(r) => {
            let l = r.lines();
            let _ = write!(
                out,
                "; raster density, {} × {} cells of {} m × {} m",
                l.columns, l.rows, l.cell.x, l.cell.y
            );
        }
    }
    out
}

/// The explanation of the difference for one reported number, from what the runs show.
fn explanation(r: &crate::paper::Reported, o: &Outcome, ours: f64) -> String {
    let diff = ours - r.paper;
    if diff.abs() < 0.5 {
        return "Reproduced (within half a percentage point).".into();
    }
    match (r.section, r.quantity) {
        ("5.2", _) => {
            let (cap, n) = at_cap(o);
            let rise = late_rise(o);
            format!(
                "Not reproduced. At 150 s {cap} of {n} agents sit at the altitude cap z_max − r^z, and H rose by {:.1} % of its final value over the last 15 s, so the run had not converged. The paper does not give r^q, r^z or the initial δ (we use the public PTZ code's 0.05 m, 0.05 m and 20°); the sensitivity table below shows how much the end coverage moves with them, and the public MATLAB code itself reaches only 32 % at 40 s from this start ([docs/model.md §7](model.md#7-values-the-paper-does-not-give-our-choices)). All six agents start with equal quality, so their overlaps start as ties, with no force between them. The start is also symmetric, and the run passes close to a symmetric state that it leaves by a sudden climb of H at a time set by rounding-level perturbations: versions of this code whose H agreed to 1e-9 for the first 180 to 480 steps left it at different times and ended up to 10 percentage points apart (case 1 of Section 5.2 ended at 58.7 %, 60.4 %, 66.8 % and 68.7 % in four versions of 14 December 2026, and the sensitivity rows from the same start moved by up to 27 points), so the end coverage of such a run is not a precise figure.",
                100.0 * rise
            )
        }
        ("5.1", _) if o.summary.h == 0.0 => "Not reproduced. The start puts the uncertainty disks 0.1 apart with r^u ≥ 0.1: they overlap, so every strict GV cell is empty, H = 0 and no law has anything to follow (docs/model.md, Guaranteed Voronoi cells). The paper does not say how its run leaves that state.".into(),
        ("5.1", _) => format!(
            "Not reproduced. Our centroidal run ends at {ours:.2} %: every guaranteed sensing disk lies in its own cell and in Ω. A ratio of 86.1 % means that at the end of the paper's run parts of the disks still lay in neighbours' cells or outside Ω; the paper gives neither the gains, the step nor the duration of Section 5.1 (ours are in the parameters above), so where its run stopped cannot be recovered."
        ),
        _ => String::new(),
    }
}

/// The generated Markdown and JSON, from the outcomes.
fn tables(
    outcomes: &BTreeMap<String, Outcome>,
    sensitivity: &[(Variant, Outcome)],
) -> Result<(String, String)> {
    let mut md = String::new();
    let mut entries = Vec::new();
    md.push_str("# Reproduction of Liu et al. (2022), Section 5\n\n");
    md.push_str("Generated by `cargo xtask reproduce` from the scenario files in `scenarios/paper/`; do not edit by hand\n");
    md.push_str("(`cargo xtask reproduce --check` fails when this file is stale). Every value the paper does not\n");
    md.push_str("give is marked \"our choice\" in the scenario file that uses it; `docs/model.md` gives the reasons.\n\n");
    md.push_str("## The paper's numbers and ours\n\n");
    md.push_str("| id | case | quantity | paper | ours | difference | scenario |\n|---|---|---|---|---|---|---|\n");
    for r in REPORTED {
        let o = outcomes
            .get(r.scenario)
            .with_context(|| format!("no run of {}", r.scenario))?;
        let ours = match r.quantity {
            "coverage" => pct(o.summary.coverage),
            _ => pct(o.summary.quality_ratio),
        };
        let _ = writeln!(
            md,
            "| `{}` | {} {} | {} | {:.2} % | {:.2} % | {:+.2} | `{}` |",
            r.id,
            r.section,
            r.case,
            r.quantity,
            r.paper,
            ours,
            ours - r.paper,
            o.file
        );
        entries.push(Entry {
            id: r.id,
            section: r.section,
            case: r.case,
            quantity: r.quantity,
            unit: "%",
            paper: r.paper,
            ours,
            scenario: o.file.clone(),
        });
    }
    md.push_str("\n## Each number\n\n");
    for r in REPORTED {
        let o = &outcomes[r.scenario];
        let ours = entries
            .iter()
            .find(|e| e.id == r.id)
            .map_or(f64::NAN, |e| e.ours);
        let _ = writeln!(md, "### `{}`\n", r.id);
        let _ = writeln!(md, "- Paper: {:.2} % ({}).", r.paper, r.source);
        let _ = writeln!(
            md,
            "- Ours: {ours:.2} % after {} steps ({} s).",
            o.summary.steps, o.summary.t_s
        );
        let _ = writeln!(md, "- Parameters: {}.", parameters(&o.scenario));
        let _ = writeln!(
            md,
            "- Difference: {:+.2} percentage points. {}\n",
            ours - r.paper,
            explanation(r, o, ours)
        );
    }

    md.push_str("## Qualitative claims\n\n");
    for (claim, source) in CLAIMS {
        let _ = writeln!(md, "- *{claim}* ({source}).");
    }
    md.push_str("\n| run | coverage | quality ratio | H start → end | steps where H fell | largest fall | altitude range (m) | within limits |\n|---|---|---|---|---|---|---|---|\n");
    for o in outcomes.values() {
        let alt = altitude_range(o).map_or(("–".to_owned(), "–".to_owned()), |(lo, hi, ok)| {
            (
                format!("{lo:.3} – {hi:.3}"),
                if ok { "yes" } else { "**no**" }.to_owned(),
            )
        });
        let _ = writeln!(
            md,
            "| `{}` | {:.2} % | {:.2} % | {:.4} → {:.4} | {} of {} | {:.2e} | {} | {} |",
            o.id,
            pct(o.summary.coverage),
            pct(o.summary.quality_ratio),
            o.summary.h_initial,
            o.summary.h,
            o.summary.steps_h_fell,
            o.summary.steps,
            o.summary.largest_h_fall,
            alt.0,
            alt.1
        );
    }
    if let Some(o) = outcomes.get("5.2-case4-gaussian-2.6-2") {
        let _ = writeln!(
            md,
            "\nThe Gaussian runs of Section 5.2 case 4 barely move: `H` ends at {:.4} (μ = [2.6, 2]). Eq. 28 is a normalised density, so with Σ = I (our choice) φ is at most 1/(2π) ≈ 0.16 and about {:.3} at the agents' starting points, against 1 for the uniform runs; the gradient of `H` scales with φ on the footprint boundaries, and with the paper's gains the agents move tens of times more slowly than in the uniform case. The paper's Fig. 16 shows them gathering over the peak; it does not give Σ, and the sensitivity table shows that Σ alone does not close the gap.",
            o.summary.h,
            gaussian_at_start(o)
        );
    }
    awgv_table(&mut md, outcomes);
    separate_table(&mut md, outcomes);
    md.push_str("\n## Flown runs (Figs. 11, 13, 15)\n\n");
    md.push_str("The paper shows each UAV's position and position error while it flies to its planned site, errors \"less than 0.2 m converging to 0\". In the `-flown` scenarios every agent is a quadrotor (`gvcover-vehicle`, the default 27 g vehicle) tracking the planned set-points; coverage is evaluated at the actual positions. Deviation = distance between actual and planned position after the first 2 s, against the planner's uncertainty radii.\n\n");
    md.push_str("| run | coverage (flown) | coverage (kinematic) | largest tracking error | after 2 s | horizontal deviation | vertical deviation | within r^q, r^z |\n|---|---|---|---|---|---|---|---|\n");
    for o in outcomes.values() {
        let Some(v) = &o.summary.vehicle else {
            continue;
        };
        let kinematic = outcomes
            .get(o.id.trim_end_matches("-flown"))
            .map_or(f64::NAN, |k| pct(k.summary.coverage));
        let _ = writeln!(
            md,
            "| `{}` | {:.2} % | {:.2} % | {:.2} mm | {:.2} mm | {:.2} mm | {:.2} mm | {} |",
            o.id,
            pct(o.summary.coverage),
            kinematic,
            1e3 * v.max_tracking_error_m,
            1e3 * v.max_tracking_error_after_transient_m,
            1e3 * v.max_horizontal_deviation_m,
            1e3 * v.max_vertical_deviation_m,
            if v.within_uncertainty {
                "yes"
            } else {
                "**no**"
            }
        );
    }
    md.push_str("\nOur errors are far below the paper's 0.2 m: the vehicle model has no drag, wind, motor lag or state-estimation noise, and the planned set-points move slowly (the gains of Section 5.2 give speeds of centimetres per second).\n");
    md.push_str("\n## Sensitivity to the values the paper does not give\n\n");
    md.push_str("Each row changes one value of the named base scenario and runs it to its end (150 s); the\n");
    md.push_str("other values stay as in `scenarios/paper/`.\n\n");
    md.push_str("| parameter | value | base scenario | coverage | quality ratio | H |\n|---|---|---|---|---|---|\n");
    for (v, o) in sensitivity {
        let _ = writeln!(
            md,
            "| {} | {} | `{}` | {:.2} % | {:.2} % | {:.4} |",
            v.parameter,
            v.value,
            v.base,
            pct(o.summary.coverage),
            pct(o.summary.quality_ratio),
            o.summary.h
        );
    }
    md.push_str("\n## Figures\n\nIn `docs/figures/` (regenerated by `cargo xtask reproduce`; `--no-figures` skips them):\n\n");
    for o in outcomes.values() {
        let _ = writeln!(
            md,
            "- `{0}`: [partition, start and end](figures/{0}-partition.png), [coverage and H](figures/{0}-series.png), [positions](figures/{0}-positions.png), [3-D view](figures/{0}-3d.png)",
            o.id
        );
    }
    md.push_str("- flown runs: [positions and errors](figures/5.2-case1-square-flown-errors.png) (Fig. 11), [case 2](figures/5.2-case2-rectangle-flown-errors.png) (Fig. 13), [case 3](figures/5.2-case3-concave-flown-errors.png) (Fig. 15)\n");
    md.push_str("- [Voronoi vs GV (Fig. 2)](figures/fig2-voronoi-vs-gv.png), [hyperbolic boundaries (Fig. 3)](figures/fig3-hyperbolas.png), [animation of Section 5.2 case 1](figures/5.2-case1-square.gif)\n");
    let json = serde_json::to_string_pretty(&entries)? + "\n";
    Ok((md, json))
}

/// Section 5.1 case 1 with GV and with AWGV cells over the run: our own comparison (issue 20),
/// not a number of the paper.
fn awgv_table(md: &mut String, outcomes: &BTreeMap<String, Outcome>) {
    let (Some(gv), Some(aw)) = (
        outcomes.get("5.1-case1-square"),
        outcomes.get("5.1-case1-square-awgv"),
    ) else {
        return;
    };
    md.push_str(
        "\n## Section 5.1 case 1 with the additively weighted GV partition (our own row)\n\n",
    );
    md.push_str("Not a number of the paper, which uses GV cells only: the same swarm, law, gain and step with\n");
    md.push_str("`[partition] kind = \"awgv\"` (`scenarios/paper/5.1-case1-square-awgv.toml`; `docs/model.md` says\n");
    md.push_str("when each partition is the right choice). Coverage is the union of the guaranteed disks and so\n");
    md.push_str("depends on the partition only through where the agents go; `H` counts each disk within its own cell.\n\n");
    md.push_str("| t (s) | coverage, GV | coverage, AWGV | H, GV | H, AWGV | H, AWGV / GV |\n|---|---|---|---|---|---|\n");
    let at = |o: &Outcome, t: f64| {
        o.series
            .iter()
            .min_by(|a, b| (a[0] - t).abs().total_cmp(&(b[0] - t).abs()))
            .copied()
    };
    for t in [0.0, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0] {
        let (Some(g), Some(a)) = (at(gv, t), at(aw, t)) else {
            continue;
        };
        let _ = writeln!(
            md,
            "| {:.1} | {:.2} % | {:.2} % | {:.4} | {:.4} | {:.3} |",
            g[0],
            pct(g[2]),
            pct(a[2]),
            g[1],
            a[1],
            if g[1] > 0.0 { a[1] / g[1] } else { f64::NAN }
        );
    }
    md.push_str("\nFigures: [partitions at the start](figures/awgv-vs-gv-start.png), [at the end](figures/awgv-vs-gv-end.png), [H over the run](figures/awgv-vs-gv-h.png).\n");
}

/// Section 5.1 case 4's far start with `[control] overlap = "separate"`: beyond the paper
/// (issue 17 part 5), so its own table, not a row of the paper's.
fn separate_table(md: &mut String, outcomes: &BTreeMap<String, Outcome>) {
    let rows: Vec<(&Outcome, &Outcome)> = ["0.1", "0.2"]
        .iter()
        .filter_map(|r| {
            Some((
                outcomes.get(&format!("5.1-case4-far-gv-r{r}"))?,
                outcomes.get(&format!("5.1-case4-far-gv-r{r}-separate"))?,
            ))
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    md.push_str(
        "\n## Section 5.1 case 4, far start, with `overlap = \"separate\"` (our own rows)\n\n",
    );
    md.push_str("Beyond the paper, which does not say how its run leaves the far start: the same scenarios with\n");
    md.push_str("`[control] overlap = \"separate\"` (`scenarios/paper/5.1-case4-far-gv-r*-separate.toml`). The rule that\n");
    md.push_str("made it work: an agent whose uncertainty disk overlaps another's spends its step moving apart along\n");
    md.push_str("their line of centres, by half of what leaves a gap of 0.1 (r_i + r_j) (the moves of several overlaps\n");
    md.push_str("add up), instead of following the law; once no disk overlaps, the GV cells are no longer empty and\n");
    md.push_str("the centroidal law takes over (`docs/model.md`, \"Never collide\").\n\n");
    md.push_str("| r^u (m) | paper | ours, paper policy | ours, separate | steps until no disks overlap | H, separate |\n|---|---|---|---|---|---|\n");
    for (paper, sep) in rows {
        let r = sep
            .scenario
            .swarm()
            .disk_agents()
            .and_then(|a| a.first())
            .map_or(f64::NAN, |a| a.uncertainty_m);
        let separated = separated_after(sep).map_or_else(|| "never".to_owned(), |k| k.to_string());
        let _ = writeln!(
            md,
            "| {r} | 100.00 % | {:.2} % | {:.2} % | {separated} | {:.4} |",
            pct(paper.summary.quality_ratio),
            pct(sep.summary.quality_ratio),
            sep.summary.h
        );
    }
}

/// The first step after which no two uncertainty disks overlap in a disk run's trajectory.
fn separated_after(o: &Outcome) -> Option<usize> {
    let radii: Vec<f64> = o
        .scenario
        .swarm()
        .disk_agents()?
        .iter()
        .map(|a| a.uncertainty_m)
        .collect();
    let steps = o.paths.first()?.len();
    (0..steps).find(|&k| {
        (0..radii.len()).all(|i| {
            (i + 1..radii.len()).all(|j| {
                let (a, b) = (&o.paths[i][k], &o.paths[j][k]);
                (a[1] - b[1]).hypot(a[2] - b[2]) >= radii[i] + radii[j]
            })
        })
    })
}

pub(crate) fn reproduce(root: &Path, options: &Options) -> Result<()> {
    let jobs = paper_jobs(root)?;
    let variants = variant_jobs(root)?;
    let mut all: Vec<&Job> = jobs.iter().collect();
    all.extend(variants.iter().map(|(_, j)| j));
    let mut outcomes = run_all(root, &all)?;
    let sensitivity_outcomes = outcomes.split_off(jobs.len());
    let outcomes: BTreeMap<String, Outcome> =
        outcomes.into_iter().map(|o| (o.id.clone(), o)).collect();
    let sensitivity: Vec<(Variant, Outcome)> = variants
        .into_iter()
        .map(|(v, _)| v)
        .zip(sensitivity_outcomes)
        .collect();
    let (mut md, json) = tables(&outcomes, &sensitivity)?;
    // The studies (crate::studies): the Section 5.2 ensembles and the calibration table.
    let ensembles = crate::studies::run_ensembles(root, &|case| {
        outcomes
            .get(case)
            .map(|o| (o.summary.coverage, o.summary.quality_ratio))
    })?;
    let mut studies = crate::studies::ensemble_section(&ensembles);
    studies.push_str(&crate::studies::calibration_section(root)?);
    let at = md.find("## Figures").unwrap_or(md.len());
    md.insert_str(at, &studies);
    let ensemble_json = serde_json::to_string_pretty(&ensembles)? + "\n";
    let ensemble_path = root.join("docs/reproduction-ensemble.json");
    let (md_path, json_path) = (
        root.join("docs/reproduction.md"),
        root.join("docs/reproduction.json"),
    );
    if options.check {
        let mut stale: Vec<&Path> = [(&md_path, &md), (&json_path, &json)]
            .into_iter()
            .filter(|(p, text)| {
                std::fs::read_to_string(p).map_or(true, |old| {
                    crate::studies::mask(&old) != crate::studies::mask(text)
                })
            })
            .map(|(p, _)| p.as_path())
            .collect();
        let committed: Vec<crate::studies::Stats> = std::fs::read_to_string(&ensemble_path)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        let moved = crate::studies::compare(&committed, &ensembles, crate::studies::TOLERANCE_PP);
        if !moved.is_empty() {
            eprintln!(
                "the ensemble statistics moved beyond their tolerance:\n  {}",
                moved.join("\n  ")
            );
            stale.push(ensemble_path.as_path());
        }
        if !stale.is_empty() {
            let names: Vec<String> = stale.iter().map(|p| p.display().to_string()).collect();
            bail!(
                "stale: {} (run `cargo xtask reproduce` and commit the result)",
                names.join(", ")
            );
        }
        eprintln!("docs/reproduction.md and docs/reproduction.json are up to date");
        return Ok(());
    }
    let docs = root.join("docs");
    for (name, text) in [
        ("reproduction.md", &md),
        ("reproduction.json", &json),
        ("reproduction-ensemble.json", &ensemble_json),
    ] {
        write_file(&docs, name, text.as_bytes()).with_context(|| format!("writing docs/{name}"))?;
    }
    if !options.no_figures {
        crate::figures::all(root, &outcomes)?;
    }
    eprintln!("wrote {} and {}", md_path.display(), json_path.display());
    Ok(())
}
