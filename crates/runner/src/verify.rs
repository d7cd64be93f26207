//! `gvcover verify`: the guarantee checked against sampled truth, by Monte Carlo.
//!
//! The method promises that whatever an agent's true position inside its uncertainty set (the
//! disk of radius `r^q` around the nominal ground position, the altitude in `[z − r^z, z + r^z]`),
//! the camera there sees at least its guaranteed footprint `C^gs`. [`verify`] draws every agent's
//! true position ([`Distribution`], one seeded stream per sample), builds the true footprint
//! there (the same pan, tilt and zoom; for disk sensors the sensing disk around the true
//! position), and checks
//!
//! - that every guaranteed footprint lies inside its agent's true footprint, exactly: the
//!   smallest signed distance of the guaranteed footprint's vertices to the true footprint's
//!   boundary ([`margin_in_ellipse`]; for disks the closed form `ρ_true − ρ_gs − |c_true − c_gs|`)
//!   must not fall below `−Tolerance::merge_m`. The vertices lie on the exact curves, so a vertex
//!   outside is a real violation; between two vertices the curved boundary is within
//!   `Tolerance::chord_m` of the chord, so no violation deeper than that can hide there;
//! - that the true coverage of `Ω` (the union of the true footprints, with the same partition
//!   code as `eval`) is at least the guaranteed coverage, up to the flattening's area error
//!   (`2 chord_m sup φ Σ_i 2π max(a_i, b_i)` over `∫_Ω φ`).
//!
//! Samples run in parallel on rayon's pool and are collected in index order, so the result is
//! the same for a seed whatever the number of threads.

use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};

use gvcover_geometry::{Coord, Density, Tolerance};
use gvcover_partition::{PartitionError, PtzAgent, disk_union_measure};
use gvcover_sensing::{
    PtzCamera, SensingError, footprint_at, guaranteed_footprint, margin_in_ellipse, quality,
};
use rayon::prelude::*;
use serde::Serialize;
use thiserror::Error;

use crate::sampling::{Distribution, Rng};
use crate::{EvaluateError, Scenario, Swarm, evaluate};

/// The default number of samples of `gvcover verify`.
pub const DEFAULT_SAMPLES: u64 = 10_000;

/// What to sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VerifyOptions {
    /// Number of samples, at least 1.
    pub samples: u64,
    /// The seed: the same seed gives the same samples.
    pub seed: u64,
    /// How true positions are drawn in the uncertainty sets.
    pub distribution: Distribution,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        Self {
            samples: DEFAULT_SAMPLES,
            seed: 1,
            distribution: Distribution::Uniform,
        }
    }
}

/// Why a verification could not be run.
#[derive(Debug, Error)]
pub enum VerifyError {
    /// `samples` was 0. Remedy: ask for at least one sample.
    #[error("--samples must be at least 1")]
    NoSamples,
    /// The nominal scenario could not be evaluated: a bug (the scenario was valid).
    #[error("evaluating the nominal scenario failed")]
    Evaluate(#[source] EvaluateError),
    /// A footprint at a sampled position is undefined: a bug (the pan, tilt and zoom are the
    /// nominal ones, which validation accepted).
    #[error("sample {sample}: agent {agent}: the footprint is undefined")]
    Sensing {
        /// The sample's index.
        sample: u64,
        /// The agent's index.
        agent: usize,
        /// Why.
        #[source]
        source: SensingError,
    },
    /// The partition of a sampled truth failed: a bug.
    #[error("sample {sample}: measuring the true footprints failed")]
    Partition {
        /// The sample's index.
        sample: u64,
        /// Why.
        #[source]
        source: PartitionError,
    },
    /// A result is NaN or infinite: a bug in the geometry.
    #[error("sample {sample}: {field} is not finite ({value})")]
    NonFinite {
        /// The sample's index.
        sample: u64,
        /// Which number.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Order statistics of the true coverage over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoverageStats {
    /// The smallest.
    pub min: f64,
    /// The mean (summed in sample order).
    pub mean: f64,
    /// The 5th percentile (the sample of rank `⌊0.05 (n − 1)⌋` from the smallest).
    pub p05: f64,
    /// The largest.
    pub max: f64,
}

/// What went wrong in a sample, if anything.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ViolationKind {
    /// A guaranteed footprint is not inside its agent's true footprint.
    Containment,
    /// The true coverage is below the guaranteed coverage.
    Coverage,
}

/// One sample: the true positions and what they give.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleEntry {
    /// Its index, from 0.
    pub sample: u64,
    /// The smallest containment margin over the agents, metres (positive: every guaranteed
    /// footprint strictly inside); `null` when no agent has a guaranteed footprint.
    pub margin_m: Option<f64>,
    /// The agent that reaches it.
    pub agent: Option<usize>,
    /// The coverage of `Ω` by the true footprints.
    pub true_coverage: f64,
    /// `null`, `"containment"` or `"coverage"`.
    pub violation: Option<ViolationKind>,
    /// Every agent's true position `[x, y, z]` (disk sensors: `z = 0`).
    pub positions: Vec<[f64; 3]>,
}

/// The result of [`verify`]; serialises to the JSON object of `gvcover verify --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// The number of samples.
    pub samples: u64,
    /// The seed.
    pub seed: u64,
    /// `uniform` or `gaussian`.
    pub distribution: &'static str,
    /// The number of samples with a violation.
    pub violations: u64,
    /// The coverage by the guaranteed footprints at the nominal positions (`eval`'s `coverage`).
    pub guaranteed_coverage: f64,
    /// The true coverage over the samples.
    pub true_coverage: CoverageStats,
    /// The sample with the smallest margin among the violating samples if there are any, else
    /// among all (the smallest true coverage when no agent has a guaranteed footprint).
    pub worst: SampleEntry,
}

/// Each agent's nominal state, prepared once.
enum Prepared {
    Ptz {
        camera: PtzCamera,
        agents: Vec<PtzAgent>,
        /// The vertices of each guaranteed footprint (empty for an empty one).
        guaranteed: Vec<Vec<Coord<f64>>>,
        /// Each agent's nominal quality: the partition of the true footprints uses it (the
        /// coverage, a union, does not depend on it; a true altitude may leave the limits
        /// where the quality is defined).
        qualities: Vec<f64>,
    },
    Disk {
        /// `(centre, sensing radius, uncertainty radius)`.
        agents: Vec<(Coord<f64>, f64, f64)>,
    },
}

/// Runs the Monte-Carlo check; `progress` is called with the number of samples done so far (from
/// worker threads, in no particular order).
pub fn verify(
    scenario: &Scenario,
    options: &VerifyOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Verification, VerifyError> {
    if options.samples == 0 {
        return Err(VerifyError::NoSamples);
    }
    let region = scenario.region();
    let density = scenario.density();
    let tol = Tolerance::for_extent(region.extent());
    let nominal = evaluate(scenario).map_err(VerifyError::Evaluate)?;
    let prepared = match scenario.swarm() {
        Swarm::Ptz { camera, agents } => {
            let guaranteed = agents
                .iter()
                .enumerate()
                .map(|(agent, a)| {
                    guaranteed_footprint(camera, &a.pose, &a.uncertainty, &tol)
                        .map(|g| g.polygon.points)
                        .map_err(|source| VerifyError::Sensing {
                            sample: 0,
                            agent,
                            source,
                        })
                })
                .collect::<Result<_, _>>()?;
            let qualities = agents
                .iter()
                .enumerate()
                .map(|(agent, a)| {
                    quality(&camera.limits, &a.pose, &a.uncertainty).map_err(|source| {
                        VerifyError::Sensing {
                            sample: 0,
                            agent,
                            source,
                        }
                    })
                })
                .collect::<Result<_, _>>()?;
            Prepared::Ptz {
                camera: *camera,
                agents: agents.clone(),
                guaranteed,
                qualities,
            }
        }
        Swarm::Disk { agents, .. } => Prepared::Disk {
            agents: agents
                .iter()
                .map(|a| (a.q, a.radius_m, a.uncertainty_m))
                .collect(),
        },
    };
    let context = Context {
        scenario,
        density,
        tol,
        region_measure: nominal.region_measure,
        guaranteed_coverage: nominal.coverage,
        density_sup: density_sup(density),
        options: *options,
        prepared,
    };
    let done = AtomicU64::new(0);
    let results: Vec<SampleEntry> = (0..options.samples)
        .into_par_iter()
        .map(|i| {
            let r = context.sample(i);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            r
        })
        .collect::<Result<_, _>>()?;

    let n = results.len();
    let mut coverages: Vec<f64> = results.iter().map(|s| s.true_coverage).collect();
    let mean = coverages.iter().sum::<f64>() / n as f64;
    coverages.sort_by(f64::total_cmp);
    let violations = results.iter().filter(|s| s.violation.is_some()).count() as u64;
    let key = |s: &SampleEntry| s.margin_m.unwrap_or(f64::INFINITY);
    let worst = results
        .iter()
        .filter(|s| violations == 0 || s.violation.is_some())
        .min_by(|a, b| {
            key(a)
                .total_cmp(&key(b))
                .then(a.true_coverage.total_cmp(&b.true_coverage))
        })
        .cloned()
        .unwrap_or_else(|| results[0].clone());
    Ok(Verification {
        samples: options.samples,
        seed: options.seed,
        distribution: options.distribution.name(),
        violations,
        guaranteed_coverage: context.guaranteed_coverage,
        true_coverage: CoverageStats {
            min: coverages[0],
            mean,
            p05: coverages[((n - 1) as f64 * 0.05).floor() as usize],
            max: coverages[n - 1],
        },
        worst,
    })
}

/// `sup φ`: 1 for the uniform density, the peak of a Gaussian.
fn density_sup(density: &Density) -> f64 {
    match density {
        Density::Uniform => 1.0,
        Density::Gaussian(g) => g.peak(),
    }
}

struct Context<'a> {
    scenario: &'a Scenario,
    density: &'a Density,
    tol: Tolerance,
    region_measure: f64,
    guaranteed_coverage: f64,
    density_sup: f64,
    options: VerifyOptions,
    prepared: Prepared,
}

impl Context<'_> {
    /// One sample: draw, build the true footprints, measure.
    fn sample(&self, index: u64) -> Result<SampleEntry, VerifyError> {
        let mut rng = Rng::stream(self.options.seed, index);
        let distribution = self.options.distribution;
        let region = self.scenario.region();
        let mut worst: Option<(f64, usize)> = None;
        let mut note = |margin: f64, agent: usize| {
            if worst.is_none_or(|(m, _)| margin < m) {
                worst = Some((margin, agent));
            }
        };
        let mut positions = Vec::new();
        // The largest semi-axes of the true footprints, for the coverage's flattening error.
        let mut axes_sum = 0.0;
        let covered = match &self.prepared {
            Prepared::Ptz {
                camera,
                agents,
                guaranteed,
                qualities: nominal_qualities,
            } => {
                let mut ellipses = Vec::with_capacity(agents.len());
                let mut qualities = Vec::with_capacity(agents.len());
                for (agent, (a, gs)) in agents.iter().zip(guaranteed).enumerate() {
                    let u = a.uncertainty;
                    let [dx, dy, dz] = rng.offset(distribution, u.horizontal_m, u.vertical_m);
                    let mut pose = a.pose;
                    pose.q = Coord {
                        x: pose.q.x + dx,
                        y: pose.q.y + dy,
                    };
                    pose.z_m += dz;
                    positions.push([pose.q.x, pose.q.y, pose.z_m]);
                    if pose.z_m <= 0.0 {
                        // On the ground the camera sees nothing; the guaranteed footprint of
                        // such an agent is empty (`z − r^z ≤ 0`), so there is nothing to check.
                        continue;
                    }
                    let sensing = |source| VerifyError::Sensing {
                        sample: index,
                        agent,
                        source,
                    };
                    let ellipse =
                        footprint_at(&pose, pose.z_m, camera.footprint).map_err(sensing)?;
                    axes_sum += ellipse.a.max(ellipse.b);
                    if let Some(m) = margin_in_ellipse(&ellipse, gs) {
                        note(m.margin_m, agent);
                    }
                    ellipses.push(ellipse);
                    qualities.push(nominal_qualities[agent]);
                }
                // The union of the true footprints over Ω, as `eval` measures the guaranteed
                // ones (noisy runs measure their true coverage with the same function).
                crate::noise::ellipses_covered(
                    region,
                    self.density,
                    &ellipses,
                    &qualities,
                    &self.tol,
                )
                .map_err(|source| VerifyError::Partition {
                    sample: index,
                    source,
                })?
            }
            Prepared::Disk { agents } => {
                let mut disks = Vec::with_capacity(agents.len());
                for (agent, &(q, radius, uncertainty)) in agents.iter().enumerate() {
                    let [dx, dy, _] = rng.offset(distribution, uncertainty, 0.0);
                    let c = Coord {
                        x: q.x + dx,
                        y: q.y + dy,
                    };
                    positions.push([c.x, c.y, 0.0]);
                    let guaranteed = radius - uncertainty;
                    if guaranteed > 0.0 {
                        note(radius - guaranteed - (c - q).x.hypot((c - q).y), agent);
                    }
                    axes_sum += radius;
                    disks.push((c, radius));
                }
                disk_union_measure(region, self.density, &disks, &self.tol)
            }
        };
        let true_coverage = if self.region_measure > 0.0 {
            covered / self.region_measure
        } else {
            0.0
        };
        for (field, value) in [
            ("true_coverage", true_coverage),
            ("margin_m", worst.map_or(0.0, |w| w.0)),
        ] {
            if !value.is_finite() {
                return Err(VerifyError::NonFinite {
                    sample: index,
                    field,
                    value,
                });
            }
        }
        let coverage_slack = if self.region_measure > 0.0 {
            2.0 * self.tol.chord_m * self.density_sup * std::f64::consts::TAU * axes_sum
                / self.region_measure
        } else {
            0.0
        };
        let violation = if worst.is_some_and(|(m, _)| m < -self.tol.merge_m) {
            Some(ViolationKind::Containment)
        } else if true_coverage < self.guaranteed_coverage - coverage_slack {
            Some(ViolationKind::Coverage)
        } else {
            None
        };
        Ok(SampleEntry {
            sample: index,
            margin_m: worst.map(|w| w.0),
            agent: worst.map(|w| w.1),
            true_coverage,
            violation,
            positions,
        })
    }
}

impl Verification {
    /// The JSON object of `gvcover verify --json`.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }
}

impl fmt::Display for Verification {
    /// The readable summary `gvcover verify` prints.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pct = |x: f64| 100.0 * x;
        writeln!(f, "samples              {}", self.samples)?;
        writeln!(f, "seed                 {}", self.seed)?;
        writeln!(f, "distribution         {}", self.distribution)?;
        writeln!(f, "violations           {}", self.violations)?;
        writeln!(
            f,
            "guaranteed coverage  {:.4} %",
            pct(self.guaranteed_coverage)
        )?;
        let c = &self.true_coverage;
        writeln!(
            f,
            "true coverage        min {:.4} %, p05 {:.4} %, mean {:.4} %, max {:.4} %",
            pct(c.min),
            pct(c.p05),
            pct(c.mean),
            pct(c.max)
        )?;
        let w = &self.worst;
        match (w.margin_m, w.agent) {
            (Some(m), Some(a)) => writeln!(
                f,
                "worst                sample {}: margin {m:.6e} m (agent {a}), true coverage {:.4} %{}",
                w.sample,
                pct(w.true_coverage),
                match w.violation {
                    Some(ViolationKind::Containment) => ", containment violated",
                    Some(ViolationKind::Coverage) => ", coverage below the guarantee",
                    None => "",
                }
            ),
            _ => writeln!(
                f,
                "worst                sample {}: no guaranteed footprint; true coverage {:.4} %",
                w.sample,
                pct(w.true_coverage)
            ),
        }
    }
}
