//! The sweep file, version 1: parsed and checked field by field, every problem reported at once.
//!
//! ```toml
//! base = "../paper/5.2-case3-concave.toml"   # relative to this file
//! name = "zoom-gain-vs-start-fov"
//!
//! [[axis]]
//! field = "control.gains.zoom"               # or several fields that take the same value:
//! values = [0.0005, 0.005, 0.05]             # field = ["uncertainty.horizontal", "uncertainty.vertical"]
//! [[axis]]
//! field = "control.duration"
//! linspace = [20.0, 60.0, 3]                 # start, stop, count (logspace: geometric)
//!
//! [ensemble]
//! seeds = 16                                 # or a list: seeds = [1, 2, 3, 4]
//! perturb_m = 1e-9
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;
use toml::de::DeTable;

use super::{FieldPath, SweepError};
use crate::MAX_LENGTH_M;
use crate::problem::Source;

/// The most runs one sweep may have.
pub const MAX_RUNS: usize = 1_000_000;

/// One axis: the fields it sets (all to the same value) and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The fields, as paths into the scenario's TOML.
    pub fields: Vec<FieldPath>,
    /// The values, in order.
    pub values: Vec<toml::Value>,
}

impl Axis {
    /// The axis's name in messages and tables: its fields joined by ` = `.
    pub fn label(&self) -> String {
        let names: Vec<&str> = self.fields.iter().map(FieldPath::as_str).collect();
        names.join(" = ")
    }
}

/// Each grid point repeated per seed, the agents' starts moved by at most `perturb_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ensemble {
    /// The seeds, in order.
    pub seeds: Vec<u64>,
    /// The largest horizontal displacement of a start, metres.
    pub perturb_m: f64,
}

/// A checked sweep file.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFile {
    /// The sweep file, as given.
    pub file: PathBuf,
    /// The sweep's name.
    pub name: String,
    /// The base scenario, resolved against the sweep file's directory.
    pub base: PathBuf,
    /// The axes; the runs are their product, the first axis varying slowest.
    pub axes: Vec<Axis>,
    /// The ensemble, if any.
    pub ensemble: Option<Ensemble>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    version: Option<Spanned<i64>>,
    base: Option<Spanned<String>>,
    name: Option<Spanned<String>>,
    description: Option<Spanned<String>>,
    axis: Option<Vec<Spanned<RawAxis>>>,
    ensemble: Option<Spanned<RawEnsemble>>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Fields {
    One(String),
    Many(Vec<String>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    field: Option<Spanned<Fields>>,
    values: Option<Spanned<Vec<toml::Value>>>,
    linspace: Option<Spanned<Vec<f64>>>,
    logspace: Option<Spanned<Vec<f64>>>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Seeds {
    Count(i64),
    List(Vec<i64>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEnsemble {
    seeds: Option<Spanned<Seeds>>,
    perturb_m: Option<Spanned<f64>>,
}

struct Checker<'s> {
    source: &'s Source<'s>,
    problems: Vec<String>,
}

impl Checker<'_> {
    fn report(&mut self, path: &str, span: Option<std::ops::Range<usize>>, message: &str) {
        let p = self.source.problem(path, span, None, message);
        self.problems.push(p.to_string());
    }
}

impl SweepFile {
    /// Reads and checks the sweep file at `path` (not yet the base scenario or the runs: see
    /// [`Sweep::load`](super::Sweep::load)).
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Checks the sweep file `text`; `file` names it in messages and anchors `base`.
    pub fn parse(text: &str, file: &Path) -> Result<Self, SweepError> {
        let source = Source::new(text);
        let invalid = |problems| SweepError::Invalid {
            file: file.to_path_buf(),
            problems,
        };
        let (root, errors) = DeTable::parse_recoverable(text);
        if !errors.is_empty() {
            return Err(invalid(
                errors
                    .iter()
                    .map(|e| source.toml_problem(e, None, true).to_string())
                    .collect(),
            ));
        }
        let raw: RawSweep = serde::Deserialize::deserialize(toml::de::Deserializer::from(
            root.clone(),
        ))
        .map_err(|e| {
            invalid(vec![
                source
                    .toml_problem(&e, Some(root.get_ref()), false)
                    .to_string(),
            ])
        })?;
        let mut c = Checker {
            source: &source,
            problems: Vec::new(),
        };
        if let Some(v) = &raw.version
            && *v.get_ref() != 1
        {
            c.report(
                "version",
                Some(v.span()),
                "this gvcover reads sweep files of version 1",
            );
        }
        let _ = &raw.description;
        let base = match &raw.base {
            None => {
                c.report(
                    "base",
                    None,
                    "is required: the base scenario file, relative to the sweep file",
                );
                None
            }
            Some(b) if b.get_ref().trim().is_empty() => {
                c.report("base", Some(b.span()), "must not be empty");
                None
            }
            Some(b) => {
                let dir = file.parent().unwrap_or_else(|| Path::new(""));
                Some(dir.join(b.get_ref()))
            }
        };
        let name = match &raw.name {
            None => {
                c.report(
                    "name",
                    None,
                    "is required: name the sweep, e.g. name = \"zoom-gain\"",
                );
                None
            }
            Some(n) if n.get_ref().trim().is_empty() => {
                c.report("name", Some(n.span()), "must not be empty");
                None
            }
            Some(n) => Some(n.get_ref().clone()),
        };
        let mut axes = Vec::new();
        for (k, a) in raw.axis.iter().flatten().enumerate() {
            if let Some(axis) = c.axis(k, a) {
                axes.push(axis);
            }
        }
        let ensemble = raw.ensemble.as_ref().and_then(|e| c.ensemble(e));
        let mut runs: usize = 1;
        for a in &axes {
            runs = runs.saturating_mul(a.values.len());
        }
        if let Some(e) = &ensemble {
            runs = runs.saturating_mul(e.seeds.len());
        }
        if runs > MAX_RUNS {
            c.report(
                "axis",
                None,
                &format!("the product has {runs} runs, more than the limit of {MAX_RUNS}: split the study into several sweeps"),
            );
        }
        let Checker { problems, .. } = c;
        match (base, name, problems.is_empty()) {
            (Some(base), Some(name), true) => Ok(SweepFile {
                file: file.to_path_buf(),
                name,
                base,
                axes,
                ensemble,
            }),
            _ => Err(invalid(problems)),
        }
    }
}

impl Checker<'_> {
    fn axis(&mut self, k: usize, raw: &Spanned<RawAxis>) -> Option<Axis> {
        let at = format!("axis[{k}]");
        let a = raw.get_ref();
        let fields = match &a.field {
            None => {
                self.report(
                    &format!("{at}.field"),
                    Some(raw.span()),
                    "is required: a dotted path into the scenario, e.g. field = \"control.gains.zoom\"",
                );
                None
            }
            Some(f) => {
                let names: Vec<&String> = match f.get_ref() {
                    Fields::One(s) => vec![s],
                    Fields::Many(v) => v.iter().collect(),
                };
                if names.is_empty() {
                    self.report(
                        &format!("{at}.field"),
                        Some(f.span()),
                        "must name at least one field",
                    );
                }
                let parsed: Vec<Option<FieldPath>> = names
                    .iter()
                    .map(|n| match FieldPath::parse(n) {
                        Ok(p) => Some(p),
                        Err(why) => {
                            self.report(&format!("{at}.field"), Some(f.span()), &why);
                            None
                        }
                    })
                    .collect();
                parsed
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
                    .filter(|v| !v.is_empty())
            }
        };
        let given = [
            a.values.is_some(),
            a.linspace.is_some(),
            a.logspace.is_some(),
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            self.report(
                &at,
                Some(raw.span()),
                "needs exactly one of values = [...], linspace = [start, stop, count] or logspace = [start, stop, count]",
            );
            return None;
        }
        let values = if let Some(v) = &a.values {
            if v.get_ref().is_empty() {
                self.report(
                    &format!("{at}.values"),
                    Some(v.span()),
                    "is empty, so the product of the axes has no runs: give at least one value",
                );
                None
            } else {
                Some(v.get_ref().clone())
            }
        } else if let Some(l) = &a.linspace {
            self.spaced(&format!("{at}.linspace"), l, false)
        } else if let Some(l) = &a.logspace {
            self.spaced(&format!("{at}.logspace"), l, true)
        } else {
            None
        };
        Some(Axis {
            fields: fields?,
            values: values?,
        })
    }

    /// `[start, stop, count]`: `count` values from `start` to `stop`, evenly (or geometrically).
    fn spaced(
        &mut self,
        at: &str,
        l: &Spanned<Vec<f64>>,
        geometric: bool,
    ) -> Option<Vec<toml::Value>> {
        let v = l.get_ref();
        let [start, stop, count] = v.as_slice() else {
            self.report(at, Some(l.span()), "must be [start, stop, count]");
            return None;
        };
        let (start, stop, count) = (*start, *stop, *count);
        if !start.is_finite() || !stop.is_finite() {
            self.report(at, Some(l.span()), "start and stop must be finite numbers");
            return None;
        }
        if geometric && (start <= 0.0 || stop <= 0.0) {
            self.report(
                at,
                Some(l.span()),
                "start and stop of a logspace must be positive",
            );
            return None;
        }
        if !(count >= 1.0) || count.fract() != 0.0 || count > MAX_RUNS as f64 {
            self.report(
                at,
                Some(l.span()),
                &format!("the count must be a whole number from 1 to {MAX_RUNS} (0 would leave the product empty)"),
            );
            return None;
        }
        // A whole number at most MAX_RUNS: the conversions are exact.
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let values = {
            let n = count as usize;
            (0..n)
                .map(|k| {
                    let f = if n == 1 {
                        0.0
                    } else {
                        k as f64 / (n - 1) as f64
                    };
                    let x = if k + 1 == n && n > 1 {
                        stop
                    } else if geometric {
                        start * (stop / start).powf(f)
                    } else {
                        start + (stop - start) * f
                    };
                    toml::Value::Float(x)
                })
                .collect()
        };
        Some(values)
    }

    fn ensemble(&mut self, raw: &Spanned<RawEnsemble>) -> Option<Ensemble> {
        let e = raw.get_ref();
        let seeds = match &e.seeds {
            None => {
                self.report(
                    "ensemble.seeds",
                    Some(raw.span()),
                    "is required: a count (seeds = 16, the seeds 1 to 16) or a list of seeds",
                );
                None
            }
            Some(s) => match s.get_ref() {
                Seeds::Count(n) if *n >= 1 && (*n as u64 as usize) <= MAX_RUNS => {
                    Some((1..=*n as u64).collect())
                }
                Seeds::Count(_) => {
                    self.report(
                        "ensemble.seeds",
                        Some(s.span()),
                        &format!("a count of seeds must be from 1 to {MAX_RUNS}"),
                    );
                    None
                }
                Seeds::List(list) if list.is_empty() => {
                    self.report(
                        "ensemble.seeds",
                        Some(s.span()),
                        "is empty: give at least one seed",
                    );
                    None
                }
                Seeds::List(list) => {
                    let mut seen = std::collections::BTreeSet::new();
                    let mut out = Vec::new();
                    for &k in list {
                        if k < 0 {
                            self.report(
                                "ensemble.seeds",
                                Some(s.span()),
                                "seeds must not be negative",
                            );
                            return None;
                        }
                        if !seen.insert(k) {
                            self.report(
                                "ensemble.seeds",
                                Some(s.span()),
                                &format!("seed {k} is listed twice: the runs would be the same"),
                            );
                            return None;
                        }
                        out.push(k as u64);
                    }
                    Some(out)
                }
            },
        };
        let perturb_m = match &e.perturb_m {
            None => {
                self.report(
                    "ensemble.perturb_m",
                    Some(raw.span()),
                    "is required: the largest displacement of a start in metres, e.g. perturb_m = 1e-9",
                );
                None
            }
            Some(p) => {
                let v = *p.get_ref();
                if v.is_finite() && (0.0..=MAX_LENGTH_M).contains(&v) {
                    Some(v)
                } else {
                    self.report(
                        "ensemble.perturb_m",
                        Some(p.span()),
                        &format!("must be a finite length in [0, {MAX_LENGTH_M:e}] m"),
                    );
                    None
                }
            }
        };
        Some(Ensemble {
            seeds: seeds?,
            perturb_m: perturb_m?,
        })
    }
}
