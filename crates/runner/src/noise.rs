//! Noisy localisation in runs: the `[noise]` table of a scenario (issue 17, part 2).
//!
//! ```toml
//! [noise]
//! localisation = { kind = "uniform", seed = 7 }   # or kind = "gaussian"
//! ```
//!
//! At every step the planner sees each agent at an estimated position, the truth plus an offset
//! drawn in the agent's uncertainty set with the draws of `gvcover verify` ([`Rng::offset`]:
//! uniform, or a normal truncated to the set; one stream per step, [`Rng::stream`]`(seed, step)`,
//! the agents in index order). The law's displacement is computed at the estimate and applied to
//! the truth (`gvcover_control::localisation`). A PTZ estimate's altitude is limited to
//! `sensor.altitude_range`, where the quality is defined; the truth lies in that range, so the
//! limit only moves the estimate toward the truth and it stays in the uncertainty set.
//!
//! `timeseries.csv` gains `true_coverage` (the measure of `Ω` seen by the true footprints at the
//! true positions, over `∫_Ω φ`, measured as `gvcover verify` measures it: [`true_coverage`]);
//! `H`, `coverage` and `quality_ratio` stay the planner's, at the estimate, so `coverage` is the
//! guaranteed coverage. `summary.json` adds `guaranteed_coverage` and `true_coverage`.
//!
//! Validation rejects a missing or unknown `kind`, a seed that is not a non-negative integer,
//! unknown keys, `[noise]` without `[control]` and with `[vehicle]`.

use std::ops::Range;

use gvcover_control::Localisation;
use gvcover_geometry::{Coord, CurveId, CurvedPolygon, Density, Ellipse, Region, Tolerance};
use gvcover_partition::{PartitionError, disk_union_measure, quality_partition};
use gvcover_sensing::{SensingError, footprint_at};
use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use crate::problem::{Problem, Source};
use crate::sampling::{Distribution, Rng};
use crate::{ControlSpec, Swarm};

/// `[noise]` as written in the file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawNoise {
    pub(crate) localisation: Option<Spanned<RawLocalisation>>,
}

/// `noise.localisation`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLocalisation {
    pub(crate) kind: Option<Spanned<String>>,
    pub(crate) seed: Option<Spanned<i64>>,
}

/// A validated `[noise]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NoiseSpec {
    /// How the estimates are drawn in the uncertainty sets.
    pub distribution: Distribution,
    /// The seed (`noise.localisation.seed`, 0 when absent).
    pub seed: u64,
}

/// The estimates of a noisy run (module docs): a pure function of the seed, the step and the
/// truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledLocalisation {
    spec: NoiseSpec,
}

impl SampledLocalisation {
    /// The estimates `spec` draws.
    pub fn new(spec: NoiseSpec) -> Self {
        Self { spec }
    }
}

impl Localisation for SampledLocalisation {
    fn estimate(&self, step: u64, truth: &Swarm) -> Swarm {
        let mut rng = Rng::stream(self.spec.seed, step);
        let d = self.spec.distribution;
        let mut out = truth.clone();
        match &mut out {
            Swarm::Ptz { camera, agents } => {
                let (lo, hi) = (camera.limits.z_min_m, camera.limits.z_max_m);
                for a in agents {
                    let u = a.uncertainty;
                    let [dx, dy, dz] = rng.offset(d, u.horizontal_m, u.vertical_m);
                    a.pose.q = Coord {
                        x: a.pose.q.x + dx,
                        y: a.pose.q.y + dy,
                    };
                    a.pose.z_m = (a.pose.z_m + dz).clamp(lo, hi.max(lo));
                }
            }
            Swarm::Disk { agents, .. } => {
                for a in agents {
                    let [dx, dy, _] = rng.offset(d, a.uncertainty_m, 0.0);
                    a.q = Coord {
                        x: a.q.x + dx,
                        y: a.q.y + dy,
                    };
                }
            }
        }
        out
    }
}

/// Why the true coverage could not be measured: a bug (the true states are within the limits).
#[derive(Debug, Error)]
pub enum TrueCoverageError {
    /// A true footprint is undefined.
    #[error("agent {agent}: the true footprint is undefined")]
    Sensing {
        /// The agent.
        agent: usize,
        /// Why.
        #[source]
        source: SensingError,
    },
    /// The union of the true footprints could not be measured.
    #[error("measuring the true footprints failed")]
    Partition(#[source] PartitionError),
}

/// `∫ φ` over `Ω ∩ ⋃ footprints`, the footprints being PTZ footprint ellipses (ranked by
/// `qualities` for the partition, which the union does not depend on): the quality partition's
/// cells and ties, summed in that order. `gvcover verify` measures its samples with it.
pub(crate) fn ellipses_covered(
    region: &Region,
    density: &Density,
    ellipses: &[Ellipse],
    qualities: &[f64],
    tol: &Tolerance,
) -> Result<f64, PartitionError> {
    let footprints: Vec<CurvedPolygon> = ellipses
        .iter()
        .map(|e| CurvedPolygon::from_region(e, CurveId(0), tol))
        .collect();
    let p = quality_partition(region, density, &footprints, qualities, tol)?;
    Ok(p.cell_measures.iter().sum::<f64>() + p.ties.iter().map(|t| t.measure).sum::<f64>())
}

/// The true coverage of `swarm` at its (true) positions: `∫ φ` over the part of `Ω` its true
/// footprints see — each PTZ camera's footprint ellipse at its own pose, each disk sensor's
/// sensing disk, with no uncertainty taken off — over `region_measure` (`∫_Ω φ`). Measured as
/// `gvcover verify` measures a sample.
pub fn true_coverage(
    region: &Region,
    density: &Density,
    swarm: &Swarm,
    region_measure: f64,
    tol: &Tolerance,
) -> Result<f64, TrueCoverageError> {
    let covered = match swarm {
        Swarm::Ptz { camera, agents } => {
            let mut ellipses = Vec::with_capacity(agents.len());
            for (agent, a) in agents.iter().enumerate() {
                ellipses.push(
                    footprint_at(&a.pose, a.pose.z_m, camera.footprint)
                        .map_err(|source| TrueCoverageError::Sensing { agent, source })?,
                );
            }
            // Every footprint ranks alike: the union is what is measured.
            let qualities = vec![1.0; ellipses.len()];
            ellipses_covered(region, density, &ellipses, &qualities, tol)
                .map_err(TrueCoverageError::Partition)?
        }
        Swarm::Disk { agents, .. } => {
            let disks: Vec<(Coord<f64>, f64)> = agents.iter().map(|a| (a.q, a.radius_m)).collect();
            disk_union_measure(region, density, &disks, tol)
        }
    };
    Ok(if region_measure > 0.0 {
        covered / region_measure
    } else {
        0.0
    })
}

/// Validates `[noise]`, reporting every problem to `problems`; `Some(None)` without the table,
/// `None` when it is invalid.
pub(crate) fn check(
    noise: Option<&Spanned<RawNoise>>,
    control: Option<&ControlSpec>,
    vehicle: bool,
    source: &Source<'_>,
    problems: &mut Vec<Problem>,
) -> Option<Option<NoiseSpec>> {
    let Some(noise) = noise else {
        return Some(None);
    };
    let mut report = |path: &str, span: Range<usize>, value: Option<String>, why: String| {
        problems.push(source.problem(path, Some(span), value, why));
    };
    if control.is_none() {
        report(
            "noise",
            noise.span(),
            None,
            "noisy localisation applies to runs: add a [control] table".into(),
        );
        return None;
    }
    if vehicle {
        report(
            "noise",
            noise.span(),
            None,
            "noisy localisation is not supported in flown runs ([vehicle]) yet".into(),
        );
        return None;
    }
    let Some(loc) = &noise.get_ref().localisation else {
        report(
            "noise.localisation",
            noise.span(),
            None,
            "is required: localisation = { kind = \"uniform\" or \"gaussian\", seed = 7 }".into(),
        );
        return None;
    };
    let raw = loc.get_ref();
    let distribution = match &raw.kind {
        None => {
            report(
                "noise.localisation.kind",
                loc.span(),
                None,
                "is required: \"uniform\" or \"gaussian\"".into(),
            );
            None
        }
        Some(k) => match k.get_ref().as_str() {
            "uniform" => Some(Distribution::Uniform),
            "gaussian" => Some(Distribution::Gaussian),
            other => {
                report(
                    "noise.localisation.kind",
                    k.span(),
                    Some(format!("{other:?}")),
                    "is not a kind of noise: \"uniform\" or \"gaussian\"".into(),
                );
                None
            }
        },
    };
    let seed = match &raw.seed {
        None => Some(0),
        Some(s) => match u64::try_from(*s.get_ref()) {
            Ok(v) => Some(v),
            Err(_) => {
                report(
                    "noise.localisation.seed",
                    s.span(),
                    Some(s.get_ref().to_string()),
                    "must be a non-negative integer".into(),
                );
                None
            }
        },
    };
    Some(Some(NoiseSpec {
        distribution: distribution?,
        seed: seed?,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use gvcover_control::localisation::within_uncertainty;
    use gvcover_partition::{DiskPartitionKind, PtzAgent};
    use gvcover_sensing::{DiskAgent, PtzCamera, PtzLimits, PtzPose, Uncertainty};

    #[test]
    fn estimates_stay_in_the_uncertainty_sets_and_follow_the_seed() {
        let ptz = Swarm::ptz(
            PtzCamera::new(PtzLimits::paper()),
            (0..6)
                .map(|i| {
                    PtzAgent::new(
                        // One camera at the top of the altitude range: the estimate is limited.
                        PtzPose::from_degrees(
                            [f64::from(i), 1.0, if i == 0 { 2.3 } else { 1.0 }],
                            0.0,
                            0.0,
                            20.0,
                        ),
                        Uncertainty::new(0.05, 0.04),
                    )
                })
                .collect(),
        );
        let disks = Swarm::disk(
            DiskPartitionKind::Gv,
            vec![DiskAgent::new([1.0, 1.0], 0.5, 0.1); 4],
        );
        for distribution in [Distribution::Uniform, Distribution::Gaussian] {
            let l = SampledLocalisation::new(NoiseSpec {
                distribution,
                seed: 7,
            });
            for truth in [&ptz, &disks] {
                for step in 0..200 {
                    let e = l.estimate(step, truth);
                    assert!(within_uncertainty(truth, &e, 0.0), "step {step}");
                    assert_eq!(e, l.estimate(step, truth));
                    assert_ne!(&e, truth);
                }
                let other = SampledLocalisation::new(NoiseSpec {
                    distribution,
                    seed: 8,
                });
                assert_ne!(l.estimate(3, truth), other.estimate(3, truth));
                assert_ne!(l.estimate(3, truth), l.estimate(4, truth));
            }
            let z = l.estimate(0, &ptz).ptz_agents().map(|a| a[0].pose.z_m);
            assert!(z.is_some_and(|z| z <= 2.3), "{z:?}");
        }
    }
}
