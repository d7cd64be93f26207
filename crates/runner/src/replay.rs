//! `replay.html`: one self-contained page that replays a run in any browser.
//!
//! The page is the template `assets/replay.html` (markup, style and script, no external
//! resource) with the run's data written into it as one JSON object. It makes no request of any
//! kind when opened from disk. Its script API (`window.gvcoverReplay.frames`, `times`, `seek(i)`,
//! `agents(i)`, `metrics(i)`) is a contract, described in the README.
//!
//! **Where the data comes from.** The CSV files of a run hold the states and the figures, not the
//! cells and footprints. The replay reads the run directory ([`RunData`]) and re-evaluates the
//! sampled frames from `trajectory.csv` with the scenario of `final.toml` (the partition of
//! [`crate::evaluate()`], the same code as `gvcover eval`, keeping none of the cells a gradient
//! reads), in parallel. The states and `timeseries.csv` rows of each frame are copied as read, so
//! `agents(i)` and `metrics(i)` are the files' numbers; the drawn geometry is the re-evaluation
//! at those states.
//!
//! **Frame budget.** Every step is a frame while the page's geometry (estimated from the larger
//! of the first and the last frame) stays within [`FRAME_BUDGET_BYTES`]; beyond that, evenly
//! spaced steps (always the first and the last): at least two, at most [`MAX_FRAMES`], and at
//! most [`FREE_AGENT_FRAMES`] agent evaluations in all or [`RUN_SHARE`] of the run's agent-steps,
//! whichever is more. Rings are simplified (Douglas-Peucker) to
//! [`SIMPLIFY_REL`] of the region's extent, coarser for large swarms (times `√(n / 200)` for `n`
//! agents over 200), and written as integers on a grid of [`QUANTUM_REL`] of the extent, each
//! vertex as the step from the one before. So the 750-step 6-agent paper run keeps all 751
//! frames in 4.3 MB, and a 1,000-agent run keeps from 10 frames (21 steps) to 37 (751 steps) with
//! coarser rings; the page
//! says which frames it holds.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::slice::ChunksExact;

use gvcover_geometry::{Coord, MultiPolygon};
use gvcover_partition::{Evaluation, Retain};
use rayon::prelude::*;
use thiserror::Error;

use crate::output::write_file;
use crate::rundir::{RunData, RunDirError};
use crate::{EvaluateError, Swarm, evaluate_retaining};

/// The template: markup, style and script; `/*GVCOVER_DATA*/null` is replaced by the data.
const TEMPLATE: &str = include_str!("../assets/replay.html");

/// The marker in [`TEMPLATE`] that the data replaces.
pub(crate) const DATA_MARKER: &str = "/*GVCOVER_DATA*/null";

/// The size the frames' geometry may take before frames are dropped, bytes.
pub const FRAME_BUDGET_BYTES: usize = 4_500_000;

/// The most frames a replay holds.
pub const MAX_FRAMES: usize = 2_000;

/// Agent evaluations (frames × agents) the frames may always cost.
pub const FREE_AGENT_FRAMES: usize = 10_000;

/// Beyond [`FREE_AGENT_FRAMES`], the share of the run's agent-steps the frames may cost: a
/// replay of a large swarm re-evaluates a few frames, not a run's worth (5 frames of a
/// 10,000-agent 100-step run, 37 of a 1,000-agent 750-step one).
pub const RUN_SHARE: f64 = 0.05;

/// Ring simplification tolerance, relative to the region's extent (under a pixel of the page's
/// 640 px view).
pub const SIMPLIFY_REL: f64 = 1e-3;

/// The grid the rings are written on, relative to the region's extent (a tenth of
/// [`SIMPLIFY_REL`]).
pub const QUANTUM_REL: f64 = 1e-4;

/// The most rows of `timeseries.csv` the page's chart holds (longer series are thinned evenly).
const MAX_CHART_ROWS: usize = 5_000;

/// Why a replay could not be made.
#[derive(Debug, Error)]
pub enum ReplayError {
    /// The run directory cannot be read.
    #[error(transparent)]
    RunDir(#[from] RunDirError),
    /// A frame could not be evaluated (a state the scenario allows): a bug. Remedy: report it
    /// with the run directory.
    #[error("cannot evaluate the frame at t = {t_s} s")]
    Evaluate {
        /// The frame's time, seconds.
        t_s: f64,
        /// What failed.
        #[source]
        source: EvaluateError,
    },
    /// The page could not be written. Remedy: check the path, permissions and space.
    #[error("{}: cannot write", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

/// What a replay holds.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayInfo {
    /// Frames in the page.
    pub frames: usize,
    /// Steps of the run, the start included.
    pub steps: usize,
    /// Size of the page, bytes.
    pub bytes: usize,
    /// The ring simplification tolerance used, metres.
    pub simplify_m: f64,
}

/// A JSON number (the shortest decimal that reads back to the same `f64`); `null` if not finite.
fn num(out: &mut String, v: f64) {
    if v.is_finite() {
        let _ = write!(out, "{v:?}");
    } else {
        out.push_str("null");
    }
}

fn nums(out: &mut String, vs: impl IntoIterator<Item = f64>) {
    out.push('[');
    for (k, v) in vs.into_iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        num(out, v);
    }
    out.push(']');
}

/// A JSON string.
fn string(out: &mut String, s: &str) {
    out.push_str(&serde_json::Value::String(s.to_owned()).to_string());
}

/// Squared distance from `p` to the segment `a b`.
fn segment_distance2(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (a.x + s * dx - p.x, a.y + s * dy - p.y);
    ex * ex + ey * ey
}

/// Douglas-Peucker on the open polyline `pts[lo..=hi]`: marks the vertices to keep.
fn simplify_span(pts: &[Coord<f64>], lo: usize, hi: usize, eps2: f64, keep: &mut [bool]) {
    let mut stack = vec![(lo, hi)];
    while let Some((lo, hi)) = stack.pop() {
        if hi <= lo + 1 {
            continue;
        }
        let (mut worst, mut at) = (0.0, lo);
        for (k, &p) in pts.iter().enumerate().take(hi).skip(lo + 1) {
            let d = segment_distance2(p, pts[lo], pts[hi]);
            if d > worst {
                (worst, at) = (d, k);
            }
        }
        if worst > eps2 {
            keep[at] = true;
            stack.push((lo, at));
            stack.push((at, hi));
        }
    }
}

/// A closed ring simplified to within `eps` (its closing vertex, if any, dropped).
pub(crate) fn simplify_ring(ring: &[Coord<f64>], eps: f64) -> Vec<Coord<f64>> {
    let mut pts: &[Coord<f64>] = ring;
    if pts.len() > 1 && pts.first() == pts.last() {
        pts = &pts[..pts.len() - 1];
    }
    if pts.len() <= 4 {
        return pts.to_vec();
    }
    // Anchors: the first vertex and the one farthest from it.
    let far = (1..pts.len())
        .max_by(|&a, &b| {
            let d = |k: usize| (pts[k].x - pts[0].x).powi(2) + (pts[k].y - pts[0].y).powi(2);
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(1);
    let mut closed = pts.to_vec();
    closed.push(pts[0]);
    let mut keep = vec![false; closed.len()];
    keep[0] = true;
    keep[far] = true;
    let eps2 = eps * eps;
    simplify_span(&closed, 0, far, eps2, &mut keep);
    simplify_span(&closed, far, closed.len() - 1, eps2, &mut keep);
    pts.iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect()
}

/// How rings are written: simplified, then as integers on a grid.
struct Encoder {
    origin: Coord<f64>,
    quantum: f64,
    simplify_m: f64,
}

impl Encoder {
    fn ring(&self, out: &mut String, ring: &[Coord<f64>]) {
        let simple = simplify_ring(ring, self.simplify_m);
        out.push('[');
        let mut last: Option<(i64, i64)> = None;
        let mut first = true;
        for p in simple {
            let q = (
                ((p.x - self.origin.x) / self.quantum).round() as i64,
                ((p.y - self.origin.y) / self.quantum).round() as i64,
            );
            // The first vertex on the grid, then each as the step from the one before.
            let d = match last {
                Some(l) if l == q => continue,
                Some(l) => (q.0 - l.0, q.1 - l.1),
                None => q,
            };
            last = Some(q);
            if !first {
                out.push(',');
            }
            first = false;
            let _ = write!(out, "{},{}", d.0, d.1);
        }
        out.push(']');
    }

    /// Every ring of a multipolygon (exteriors and holes; the page fills them even-odd).
    fn rings(&self, out: &mut String, mp: &MultiPolygon<f64>) {
        out.push('[');
        let mut first = true;
        for poly in &mp.0 {
            for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
                if ring.0.len() < 3 {
                    continue;
                }
                if !first {
                    out.push(',');
                }
                first = false;
                self.ring(out, &ring.0);
            }
        }
        out.push(']');
    }

    /// One frame: the states as read (every agent of the run), and the evaluation's geometry and
    /// figures. The evaluation's agent `j` is the run's agent `alive[j]`; the others have failed
    /// (`"failed"`: their indices): empty cells and footprints, quality `null`, measure 0, so that
    /// every list of the frame is indexed by the run's agents.
    fn frame(
        &self,
        out: &mut String,
        states: ChunksExact<'_, f64>,
        e: &Evaluation,
        alive: &[usize],
    ) {
        // slot[i]: the evaluation's index of the run's agent i, if it is in the partition.
        let mut slot = vec![None; states.len()];
        for (j, &i) in alive.iter().enumerate() {
            if let Some(s) = slot.get_mut(i) {
                *s = Some(j);
            }
        }
        let agent = |i: usize| slot[i].and_then(|j| e.agents.get(j));
        out.push_str("{\"agents\":[");
        for (k, s) in states.clone().enumerate() {
            if k > 0 {
                out.push(',');
            }
            nums(out, s.iter().copied());
        }
        out.push_str("],\"cells\":[");
        for i in 0..states.len() {
            if i > 0 {
                out.push(',');
            }
            match agent(i) {
                Some(a) => self.rings(out, &a.cell),
                None => out.push_str("[]"),
            }
        }
        for (key, guaranteed) in [("fp", false), ("gfp", true)] {
            let _ = write!(out, "],\"{key}\":[");
            for i in 0..states.len() {
                if i > 0 {
                    out.push(',');
                }
                let Some(a) = agent(i) else {
                    out.push_str("[]");
                    continue;
                };
                let f = if guaranteed {
                    &a.guaranteed_footprint
                } else {
                    &a.footprint
                };
                self.ring(out, &f.ring(&e.tolerance));
            }
        }
        out.push_str("],\"q\":");
        nums(
            out,
            (0..states.len()).map(|i| agent(i).and_then(|a| a.quality).unwrap_or(f64::NAN)),
        );
        out.push_str(",\"m\":");
        nums(
            out,
            (0..states.len()).map(|i| agent(i).map_or(0.0, |a| a.cell_measure)),
        );
        if alive.len() < states.len() {
            let failed: Vec<String> = (0..states.len())
                .filter(|&i| slot[i].is_none())
                .map(|i| i.to_string())
                .collect();
            let _ = write!(out, ",\"failed\":[{}]", failed.join(","));
        }
        out.push_str(",\"ties\":[");
        for (k, t) in e.ties.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            out.push_str("{\"a\":");
            nums(
                out,
                t.agents
                    .iter()
                    .map(|&a| alive.get(a).copied().unwrap_or(a) as f64),
            );
            out.push_str(",\"r\":");
            self.rings(out, &t.region);
            out.push('}');
        }
        out.push_str("]}");
    }
}

/// `count` indices spread evenly over `0..total`, the first and the last included.
fn spread(total: usize, count: usize) -> Vec<usize> {
    if total == 0 {
        return Vec::new();
    }
    let count = count.clamp(1, total);
    if count == 1 {
        return vec![0];
    }
    (0..count).map(|k| k * (total - 1) / (count - 1)).collect()
}

/// A palette colour as `"#rrggbb"` (the colour type of plotters has public fields).
macro_rules! hex {
    ($c:expr) => {{
        let c = $c;
        format!("\"#{:02x}{:02x}{:02x}\"", c.0, c.1, c.2)
    }};
}

/// The palette of `gvcover-plot` as the page's JSON object: the agent colours and cell tints in
/// cycle order, the marker shapes (the shape of agent `i` is `markers[i / colours]`), and the
/// neutral colours.
pub(crate) fn palette_json(out: &mut String) {
    use gvcover_plot::palette;
    let n = palette::AGENT_COLOURS.len();
    let agents: Vec<String> = (0..n).map(|i| hex!(palette::agent(i))).collect();
    let fills: Vec<String> = (0..n).map(|i| hex!(palette::agent_fill(i))).collect();
    let markers: Vec<String> = palette::MARKERS
        .iter()
        .map(|m| format!("\"{}\"", m.name()))
        .collect();
    let _ = write!(
        out,
        "{{\"agents\":[{}],\"fills\":[{}],\"markers\":[{}],\"background\":{},\"neutral\":{},\"outside\":{},\"tie\":{},\"ink\":{},\"cell_edge\":{}}}",
        agents.join(","),
        fills.join(","),
        markers.join(","),
        hex!(palette::BACKGROUND),
        hex!(palette::NEUTRAL),
        hex!(palette::OUTSIDE),
        hex!(palette::TIE_FILL),
        hex!(palette::INK),
        hex!(palette::CELL_EDGE),
    );
}

/// The page's fields shared by the replay and the live explorer: name, sensor, region, palette
/// and each agent's horizontal uncertainty radius. Ends with a comma.
pub(crate) fn common_json(out: &mut String, scenario: &crate::Scenario) {
    out.push_str("\"name\":");
    string(out, scenario.name());
    let _ = write!(
        out,
        ",\"sensor\":\"{}\",\"region\":{{\"outer\":[",
        crate::sensor_name(scenario.swarm())
    );
    let point = |out: &mut String, p: &Coord<f64>| {
        nums(out, [p.x, p.y]);
    };
    for (k, p) in scenario.region().outer().iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        point(out, p);
    }
    out.push_str("],\"holes\":[");
    for (h, hole) in scenario.region().polygon().interiors().iter().enumerate() {
        if h > 0 {
            out.push(',');
        }
        out.push('[');
        let pts = &hole.0[..hole.0.len().saturating_sub(1)];
        for (k, p) in pts.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            point(out, p);
        }
        out.push(']');
    }
    out.push_str("]},\"palette\":");
    palette_json(out);
    out.push_str(",\"uncertainty_m\":");
    match scenario.swarm() {
        Swarm::Ptz { agents, .. } => nums(out, agents.iter().map(|a| a.uncertainty.horizontal_m)),
        Swarm::Disk { agents, .. } => nums(out, agents.iter().map(|a| a.uncertainty_m)),
    }
    out.push(',');
}

/// The template with `data` (one JSON object) in place; `</` is escaped so that no string in
/// the data can end the script.
pub(crate) fn page(data: &str) -> String {
    TEMPLATE.replacen(DATA_MARKER, &data.replace("</", "<\\/"), 1)
}

/// The evaluations of a run's first and last step, which the replay and the figures share.
#[derive(Debug, Clone)]
pub struct Ends {
    /// The evaluation at the start (step 0).
    pub start: Evaluation,
    /// The evaluation at the last step written.
    pub end: Evaluation,
}

impl Ends {
    /// Evaluates the first and the last step of `run` (in parallel).
    pub fn of(run: &RunData) -> Result<Self, ReplayError> {
        let last = run.trajectory.steps().saturating_sub(1);
        let (start, end) = rayon::join(|| evaluate_at(run, 0), || evaluate_at(run, last));
        Ok(Self {
            start: start?,
            end: end?,
        })
    }
}

/// The evaluation of step `k` of `run`, which keeps no cell for a gradient
/// ([`Retain::ReportsOnly`]): the page and the figures draw the reports, which are the same bit
/// for bit. A disk swarm's kept cells were most of the views' memory (the covered cells, a
/// flattened disk each, and the tagged cells of the two ends and of a frame, alive at once).
pub(crate) fn evaluate_at(run: &RunData, k: usize) -> Result<Evaluation, ReplayError> {
    evaluate_retaining(&run.scenario_at(k), Retain::ReportsOnly).map_err(|source| {
        ReplayError::Evaluate {
            t_s: run.trajectory.time(k).unwrap_or(0.0),
            source,
        }
    })
}

/// The replay page of a run read back from its directory; `ends` are the evaluations of its
/// first and last step.
pub fn replay_html(run: &RunData, ends: &Ends) -> Result<(String, ReplayInfo), ReplayError> {
    let scenario = &run.scenario;
    let n_agents = scenario.swarm().len();
    let extent = scenario.region().extent();
    let crowd = (n_agents as f64 / 200.0).sqrt().max(1.0);
    let (min, _) = scenario.region().bounds();
    let encoder = Encoder {
        origin: min,
        quantum: QUANTUM_REL * extent,
        simplify_m: SIMPLIFY_REL * extent * crowd,
    };
    let total = run.trajectory.steps();
    let encode = |k: usize, e: &Evaluation| {
        let mut s = String::new();
        if let Some(states) = run.trajectory.step(k) {
            encoder.frame(&mut s, states, e, &run.alive_at(k));
        }
        s
    };
    // The size of one frame, from the first and the last, chooses the frames.
    let last = total.saturating_sub(1);
    let (first_frame, last_frame) = (encode(0, &ends.start), encode(last, &ends.end));
    let per_frame = first_frame.len().max(last_frame.len());
    let count = (FRAME_BUDGET_BYTES / per_frame.max(1))
        .min(
            FREE_AGENT_FRAMES.max((RUN_SHARE * (n_agents * total) as f64) as usize)
                / n_agents.max(1),
        )
        .clamp(2, MAX_FRAMES);
    let picks = spread(total, count);
    let frames: Vec<String> = picks
        .par_iter()
        .map(|&k| {
            if k == 0 {
                Ok(first_frame.clone())
            } else if k == last {
                Ok(last_frame.clone())
            } else {
                evaluate_at(run, k).map(|e| encode(k, &e))
            }
        })
        .collect::<Result<_, _>>()?;

    let mut data = String::with_capacity(frames.iter().map(String::len).sum::<usize>() + 65_536);
    data.push_str("{\"mode\":\"replay\",");
    common_json(&mut data, scenario);
    let _ = write!(
        data,
        "\"quantum\":{:?},\"origin\":[{:?},{:?}],\"note\":",
        encoder.quantum, encoder.origin.x, encoder.origin.y
    );
    let note = if picks.len() == total {
        format!(
            "{} frames: every step. Rings simplified to {:.3} m.",
            picks.len(),
            encoder.simplify_m
        )
    } else {
        format!(
            "{} frames of {} steps, evenly spaced (the page keeps its geometry near {:.1} MB). Rings simplified to {:.3} m.",
            picks.len(),
            total,
            FRAME_BUDGET_BYTES as f64 / 1e6,
            encoder.simplify_m
        )
    };
    string(&mut data, &note);
    data.push_str(",\"times\":");
    nums(&mut data, picks.iter().map(|&k| run.trajectory.times()[k]));
    let row = |out: &mut String, k: usize| {
        let r = run.series[k];
        nums(out, [r.t_s, r.h, r.coverage, r.quality_ratio]);
    };
    data.push_str(",\"metrics\":[");
    for (j, &k) in picks.iter().enumerate() {
        if j > 0 {
            data.push(',');
        }
        row(&mut data, k);
    }
    data.push_str("],\"series\":[");
    for (j, k) in spread(run.series.len(), MAX_CHART_ROWS)
        .into_iter()
        .enumerate()
    {
        if j > 0 {
            data.push(',');
        }
        row(&mut data, k);
    }
    data.push_str("],\"frames\":[");
    for (j, f) in frames.iter().enumerate() {
        if j > 0 {
            data.push(',');
        }
        data.push_str(f);
    }
    data.push_str("]}");
    let html = page(&data);
    let info = ReplayInfo {
        frames: picks.len(),
        steps: total,
        bytes: html.len(),
        simplify_m: encoder.simplify_m,
    };
    Ok((html, info))
}

/// Writes `html` to `out` atomically (a failure leaves nothing).
pub(crate) fn write_page(out: &Path, html: &str) -> Result<(), ReplayError> {
    let io = |source| ReplayError::Io {
        path: out.to_path_buf(),
        source,
    };
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = out
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| io(std::io::Error::other("not a file name")))?;
    write_file(parent, name, html.as_bytes()).map_err(io)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_keeps_first_and_last() {
        assert_eq!(spread(751, 3), vec![0, 375, 750]);
        assert_eq!(spread(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(spread(1, 2), vec![0]);
        assert!(spread(0, 2).is_empty());
    }

    #[test]
    fn simplified_circle_stays_within_tolerance() {
        let n = 2000;
        let ring: Vec<Coord<f64>> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Coord {
                    x: a.cos(),
                    y: a.sin(),
                }
            })
            .collect();
        let eps = 1e-3;
        let s = simplify_ring(&ring, eps);
        // Douglas-Peucker halves arcs, so it keeps up to twice the optimum (about 70 here).
        assert!(s.len() <= 140, "{} vertices kept", s.len());
        assert!(s.len() > 20, "{} vertices kept", s.len());
        // Every original vertex lies within eps of the simplified ring.
        for p in &ring {
            let d = (0..s.len())
                .map(|k| segment_distance2(*p, s[k], s[(k + 1) % s.len()]))
                .fold(f64::INFINITY, f64::min);
            assert!(d.sqrt() <= eps * (1.0 + 1e-9), "{p:?} is {} away", d.sqrt());
        }
    }

    #[test]
    fn data_cannot_end_the_script() {
        let html = page("{\"name\":\"</script><script>alert(1)</script>\"}");
        assert_eq!(
            html.matches("</script>").count(),
            TEMPLATE.matches("</script>").count()
        );
        assert!(!html.contains(DATA_MARKER));
    }
}
