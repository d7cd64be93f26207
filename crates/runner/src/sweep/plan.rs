//! The runs of a sweep: the product of its axes (and seeds), each a validated scenario.
//!
//! A run's scenario is the base scenario's TOML document with each axis field set to the run's
//! value and, in an ensemble, every agent's horizontal start moved by a seeded displacement of at
//! most `perturb_m` (SplitMix64 from the seed and the agent's index, uniform in the disk); the
//! edited document is validated by [`Scenario::parse`], exactly as a file would be. A field that
//! the scenario format does not have is rejected there, by the format's own list of fields.
//!
//! Each run has a stable [`run_id`]: a 64-bit FNV-1a hash of its parameters (sorted by field) and
//! seed, in hexadecimal, so that the same run has the same id in every sweep, shard and order.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use serde_json::{Map, Value as Json};
use toml::{Table, Value};

use super::{FieldPath, SweepError, SweepFile};
use crate::{Problem, Scenario, ScenarioError};

/// The most problems shown per axis when generated runs are invalid.
const SHOWN_PER_AXIS: usize = 3;

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Its place in the sweep, from 0 (the first axis varies slowest, the seed fastest).
    pub index: usize,
    /// The stable id ([`run_id`]).
    pub run_id: String,
    /// Each field and the value it takes, in axis order.
    pub params: Vec<(String, Value)>,
    /// The ensemble seed, if any.
    pub seed: Option<u64>,
}

impl RunSpec {
    /// `field = value, …, seed S`, for messages.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = self
            .params
            .iter()
            .map(|(f, v)| format!("{f} = {}", value_text(v)))
            .collect();
        if let Some(s) = self.seed {
            parts.push(format!("seed {s}"));
        }
        if parts.is_empty() {
            "the base scenario".into()
        } else {
            parts.join(", ")
        }
    }
}

/// A value as TOML writes it inline.
pub(crate) fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => format!("{s:?}"),
        other => other.to_string(),
    }
}

/// The parameters as a JSON object (field → value), as `results.jsonl` writes them.
pub(crate) fn params_json(params: &[(String, Value)]) -> Map<String, Json> {
    params
        .iter()
        .map(|(f, v)| (f.clone(), serde_json::to_value(v).unwrap_or(Json::Null)))
        .collect()
}

/// 64-bit FNV-1a.
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The stable id of a run: FNV-1a of `{"field":value,…}` (fields sorted) and the seed.
///
/// ```
/// use gvcover_runner::sweep::run_id;
/// let a = run_id(&[("control.gains.zoom".into(), toml::Value::Float(0.05))], Some(3));
/// assert_eq!(a.len(), 16);
/// assert_ne!(a, run_id(&[("control.gains.zoom".into(), toml::Value::Float(0.05))], Some(4)));
/// ```
pub fn run_id(params: &[(String, Value)], seed: Option<u64>) -> String {
    let canonical = serde_json::to_string(&params_json(params)).unwrap_or_default();
    let seed = seed.map_or("null".to_owned(), |s| s.to_string());
    format!(
        "{:016x}",
        fnv1a(format!("{canonical}|seed={seed}").as_bytes())
    )
}

/// `--shard K/N`: the runs whose index is `K` modulo `N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub k: usize,
    /// The number of shards, at least 1.
    pub n: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { k: 0, n: 1 };

    /// Whether run `index` belongs to this shard.
    pub fn holds(&self, index: usize) -> bool {
        index % self.n == self.k
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl FromStr for Shard {
    type Err = SweepError;

    fn from_str(s: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::Shard {
            given: s.to_owned(),
            why: why.to_owned(),
        };
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 3/32"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("K must be a whole number from 0"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N must be a whole number from 1"))?;
        if n == 0 {
            return Err(bad("N must be at least 1"));
        }
        if k >= n {
            return Err(bad("K must be below N (shards count from 0)"));
        }
        Ok(Shard { k, n })
    }
}

/// A sweep ready to run: the checked file, the base scenario and every run, each validated.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub file: SweepFile,
    /// The base scenario's text.
    pub base_text: String,
    base_doc: Table,
    /// Every run, in sweep order.
    pub runs: Vec<RunSpec>,
    /// A hash of the base scenario, the axes and the ensemble: shards of one sweep share it.
    pub sweep_id: String,
}

/// SplitMix64.
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[-1, 1)`.
    pub(crate) fn symmetric(&mut self) -> f64 {
        // The top 53 bits, exactly representable.
        #[allow(clippy::cast_precision_loss)]
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        2.0 * u - 1.0
    }
}

/// The displacement of agent `agent`'s start for `seed`: uniform in the disk of radius `r`.
pub(crate) fn displacement(seed: u64, agent: usize, r: f64) -> (f64, f64) {
    let mut rng = SplitMix64::new(fnv1a(format!("perturb|{seed}|{agent}").as_bytes()));
    loop {
        let (x, y) = (rng.symmetric(), rng.symmetric());
        if x * x + y * y <= 1.0 {
            return (r * x, r * y);
        }
    }
}

/// Moves every agent's `position[0]` and `position[1]` in `doc` by its seeded displacement.
fn perturb(doc: &mut Table, seed: u64, r: f64) {
    let Some(Value::Array(agents)) = doc.get_mut("agents") else {
        return;
    };
    for (i, agent) in agents.iter_mut().enumerate() {
        let Some(Value::Array(p)) = agent.get_mut("position") else {
            continue;
        };
        let (dx, dy) = displacement(seed, i, r);
        for (k, d) in [(0, dx), (1, dy)] {
            if let Some(v) = p.get_mut(k) {
                let x = match v {
                    Value::Float(x) => Some(*x),
                    // Coordinates far below 2^53: exact.
                    #[allow(clippy::cast_precision_loss)]
                    Value::Integer(i) => Some(*i as f64),
                    _ => None,
                };
                if let Some(x) = x {
                    *v = Value::Float(x + d);
                }
            }
        }
    }
}

/// Why one run's scenario could not be built.
#[derive(Debug)]
pub(crate) enum BuildError {
    /// An axis path could not be written into the base document (axis index, message).
    Path(usize, String),
    /// The edited document is not a valid scenario.
    Invalid(Vec<Problem>),
}

/// The base scenario's document with `params` written (each param names an axis field) and the
/// ensemble perturbation applied; its TOML text and the validated scenario.
pub(crate) fn build(
    base_doc: &Table,
    params: &[(FieldPath, usize, Value)],
    seed: Option<u64>,
    perturb_m: f64,
    file: &Path,
) -> Result<(String, Scenario), BuildError> {
    let mut doc = base_doc.clone();
    for (path, axis, value) in params {
        path.set(&mut doc, value)
            .map_err(|m| BuildError::Path(*axis, m))?;
    }
    if let Some(seed) = seed {
        perturb(&mut doc, seed, perturb_m);
    }
    let text = toml::to_string(&doc).map_err(|e| {
        BuildError::Invalid(vec![Problem {
            path: String::new(),
            value: None,
            message: format!("cannot write the edited scenario: {e}"),
            line: None,
            column: None,
            file: None,
        }])
    })?;
    match Scenario::parse(&text, file) {
        Ok(s) => Ok((text, s)),
        Err(ScenarioError::Invalid { problems, .. }) => Err(BuildError::Invalid(
            problems
                .into_iter()
                // Lines and columns of the generated text mean nothing to the user.
                .map(|p| Problem {
                    line: None,
                    column: None,
                    file: None,
                    ..p
                })
                .collect(),
        )),
        Err(e) => Err(BuildError::Invalid(vec![Problem {
            path: String::new(),
            value: None,
            message: e.to_string(),
            line: None,
            column: None,
            file: None,
        }])),
    }
}

impl Sweep {
    /// Reads the sweep file at `path`, its base scenario, and validates every run.
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        Self::new(SweepFile::load(path)?)
    }

    /// Reads the base scenario of `file` and validates every run.
    pub fn new(file: SweepFile) -> Result<Self, SweepError> {
        let base_err = |source| SweepError::Base {
            file: file.file.clone(),
            base: file.base.clone(),
            source,
        };
        let base_text = std::fs::read_to_string(&file.base).map_err(|source| {
            base_err(ScenarioError::Read {
                file: file.base.clone(),
                source,
            })
        })?;
        Self::with_base(file, base_text)
    }

    /// As [`Sweep::new`], with the base scenario's text given (`file.base` names it).
    pub fn with_base(file: SweepFile, base_text: String) -> Result<Self, SweepError> {
        Scenario::parse(&base_text, &file.base).map_err(|source| SweepError::Base {
            file: file.file.clone(),
            base: file.base.clone(),
            source,
        })?;
        let base_doc: Table = toml::from_str(&base_text).map_err(|e| SweepError::Base {
            file: file.file.clone(),
            base: file.base.clone(),
            source: ScenarioError::Invalid {
                file: file.base.clone(),
                problems: vec![Problem {
                    path: String::new(),
                    value: None,
                    message: e.to_string(),
                    line: None,
                    column: None,
                    file: None,
                }],
            },
        })?;
        let runs = expand(&file);
        let sweep_id = identity(&file, &base_text);
        let sweep = Sweep {
            file,
            base_text,
            base_doc,
            runs,
            sweep_id,
        };
        sweep.check_runs()?;
        Ok(sweep)
    }

    /// The perturbation radius (0 without an ensemble).
    pub fn perturb_m(&self) -> f64 {
        self.file.ensemble.as_ref().map_or(0.0, |e| e.perturb_m)
    }

    /// Every field the axes set, in axis order (the columns of `results.csv`).
    pub fn fields(&self) -> Vec<String> {
        self.file
            .axes
            .iter()
            .flat_map(|a| a.fields.iter().map(|f| f.as_str().to_owned()))
            .collect()
    }

    /// The scenario of `run`, as validated at load time.
    pub fn scenario(&self, run: &RunSpec) -> Result<(String, Scenario), String> {
        let params = self.bound(run);
        build(
            &self.base_doc,
            &params,
            run.seed,
            self.perturb_m(),
            &self.file.base,
        )
        .map_err(|e| match e {
            BuildError::Path(_, m) => m,
            BuildError::Invalid(p) => {
                let lines: Vec<String> = p.iter().map(ToString::to_string).collect();
                lines.join("; ")
            }
        })
    }

    /// The run's parameters with their paths and axes.
    fn bound(&self, run: &RunSpec) -> Vec<(FieldPath, usize, Value)> {
        let mut out = Vec::new();
        for (k, axis) in self.file.axes.iter().enumerate() {
            for f in &axis.fields {
                if let Some((_, v)) = run.params.iter().find(|(name, _)| name == f.as_str()) {
                    out.push((f.clone(), k, v.clone()));
                }
            }
        }
        out
    }

    /// Validates every run; the error lists the problems by axis and run.
    fn check_runs(&self) -> Result<(), SweepError> {
        let total = self.runs.len();
        let mut problems = Vec::new();
        let mut per_axis = vec![0usize; self.file.axes.len() + 1];
        let mut hidden = 0usize;
        for run in &self.runs {
            let params = self.bound(run);
            let outcome = build(
                &self.base_doc,
                &params,
                run.seed,
                self.perturb_m(),
                &self.file.base,
            );
            let what = format!(
                "run {} of {total} (run_id {}, {})",
                run.index + 1,
                run.run_id,
                run.describe()
            );
            let found: Vec<(Option<usize>, String)> = match outcome {
                Ok(_) => continue,
                Err(BuildError::Path(k, m)) => vec![(Some(k), m)],
                Err(BuildError::Invalid(ps)) => ps
                    .iter()
                    .map(|p| {
                        let axis = self
                            .file
                            .axes
                            .iter()
                            .position(|a| a.fields.iter().any(|f| f.concerns(&p.path)));
                        let mut text = p.to_string();
                        if p.message.starts_with("unknown field") {
                            text.push_str(" (the path does not exist in the scenario format)");
                        }
                        (axis, text)
                    })
                    .collect(),
            };
            for (axis, text) in found {
                let slot = axis.unwrap_or(self.file.axes.len());
                per_axis[slot] += 1;
                if per_axis[slot] > SHOWN_PER_AXIS {
                    hidden += 1;
                    continue;
                }
                let name = match axis {
                    Some(k) => format!("axis[{k}] ({})", self.file.axes[k].label()),
                    None if run.seed.is_some() => {
                        "the base scenario with the ensemble perturbation".to_owned()
                    }
                    None => "the base scenario".to_owned(),
                };
                problems.push(format!("{name}, {what}: {text}"));
            }
        }
        if problems.is_empty() {
            return Ok(());
        }
        if hidden > 0 {
            problems.push(format!("… and {hidden} more problems of the same axes"));
        }
        Err(SweepError::Runs {
            file: self.file.file.clone(),
            problems,
        })
    }
}

/// The product of the axes and seeds, first axis slowest, seed fastest.
fn expand(file: &SweepFile) -> Vec<RunSpec> {
    let mut points: Vec<Vec<(String, Value)>> = vec![Vec::new()];
    for axis in &file.axes {
        let mut next = Vec::with_capacity(points.len() * axis.values.len());
        for p in &points {
            for v in &axis.values {
                let mut q = p.clone();
                for f in &axis.fields {
                    q.push((f.as_str().to_owned(), v.clone()));
                }
                next.push(q);
            }
        }
        points = next;
    }
    let seeds: Vec<Option<u64>> = match &file.ensemble {
        Some(e) => e.seeds.iter().map(|s| Some(*s)).collect(),
        None => vec![None],
    };
    let mut runs = Vec::with_capacity(points.len() * seeds.len());
    for params in points {
        for seed in &seeds {
            runs.push(RunSpec {
                index: runs.len(),
                run_id: run_id(&params, *seed),
                params: params.clone(),
                seed: *seed,
            });
        }
    }
    runs
}

/// The sweep's identity: the base scenario's text, the axes and the ensemble.
fn identity(file: &SweepFile, base_text: &str) -> String {
    let axes: Vec<Json> = file
        .axes
        .iter()
        .map(|a| {
            serde_json::json!({
                "fields": a.fields.iter().map(FieldPath::as_str).collect::<Vec<_>>(),
                "values": a.values.iter().map(|v| serde_json::to_value(v).unwrap_or(Json::Null)).collect::<Vec<_>>(),
            })
        })
        .collect();
    let ensemble = file
        .ensemble
        .as_ref()
        .map(|e| serde_json::json!({"seeds": e.seeds, "perturb_m": e.perturb_m}));
    let doc = serde_json::json!({"base": base_text, "axes": axes, "ensemble": ensemble});
    format!("{:016x}", fnv1a(doc.to_string().as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displacements_stay_within_the_radius_and_depend_on_the_seed() {
        let r = 1e-9;
        for seed in 1..50 {
            for agent in 0..6 {
                let (x, y) = displacement(seed, agent, r);
                assert!(x.hypot(y) <= r * (1.0 + 1e-12));
            }
        }
        assert_ne!(displacement(1, 0, r), displacement(2, 0, r));
        assert_ne!(displacement(1, 0, r), displacement(1, 1, r));
        assert_eq!(displacement(7, 3, r), displacement(7, 3, r));
    }

    #[test]
    fn shards_parse_and_refuse_bad_values() {
        assert_eq!("3/32".parse::<Shard>().unwrap(), Shard { k: 3, n: 32 });
        for bad in ["3", "1/0", "2/2", "5/3", "a/3", "-1/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad} accepted");
        }
    }

    #[test]
    fn run_ids_ignore_axis_order_but_not_values() {
        let a = ("a".to_owned(), Value::Float(1.0));
        let b = ("b".to_owned(), Value::Float(2.0));
        assert_eq!(
            run_id(&[a.clone(), b.clone()], None),
            run_id(&[b.clone(), a.clone()], None)
        );
        let one = run_id(std::slice::from_ref(&a), None);
        assert_ne!(one, run_id(&[("a".to_owned(), Value::Float(1.5))], None));
        assert_ne!(one, run_id(&[a], Some(1)));
    }
}
