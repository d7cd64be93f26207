//! Entry points shared by the libFuzzer targets (`fuzz_targets/`) and the stable-toolchain loop
//! (`src/bin/stable_fuzz.rs`). Each takes arbitrary bytes and must never panic.
//!
//! - [`scenario_parser`]: the bytes as a scenario file (lossy UTF-8) through
//!   `gvcover_runner::Scenario::parse`; a scenario that validates is also evaluated, since a
//!   valid scenario must always evaluate (`EvaluateError` is documented as a bug).
//! - [`partition`]: the bytes decoded into a swarm (PTZ cameras or disk sensors) over one of a few
//!   fixed regions, through `evaluate_ptz` / `evaluate_disk` and `ptz_gradient` / `disk_gradient`;
//!   every result that is `Ok` must be finite, with `H ≥ 0` and coverage in `[0, 1]`.

use gvcover_control::{disk_gradient, ptz_gradient};
use gvcover_geometry::{Coord, Density, Gaussian, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, Evaluation, PtzAgent, evaluate_disk, evaluate_ptz};
use gvcover_sensing::{
    DiskAgent, ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, Uncertainty,
};

/// Scenario text through the parser; a valid scenario through `evaluate` and `gradients`.
pub fn scenario_parser(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(s) = gvcover_runner::Scenario::parse(&text, "fuzz.toml".as_ref()) {
        // Keep the work bounded: big swarms are valid but slow, not interesting here.
        if s.swarm().len() <= 16 {
            let e = gvcover_runner::evaluate(&s).expect("a valid scenario evaluates");
            check_evaluation(&e);
            let g = gvcover_runner::gradients(&s).expect("a valid scenario has gradients");
            assert_eq!(g.len(), s.swarm().len());
        }
    }
}

/// Reads bytes as numbers; past the end it yields zeros.
struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    fn u16(&mut self) -> u16 {
        u16::from(self.u8()) | (u16::from(self.u8()) << 8)
    }

    /// A number in `[lo, hi]`.
    fn unit(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * f64::from(self.u16()) / f64::from(u16::MAX)
    }

    /// Mostly `[lo, hi]`; with a selector byte, also exact special values and extreme magnitudes.
    fn value(&mut self, lo: f64, hi: f64) -> f64 {
        match self.u8() % 16 {
            0 => lo,
            1 => hi,
            2 => 0.5 * (lo + hi),
            // Very small and very large magnitudes (the scenario format allows up to 1e6 m).
            3 => 10f64.powf(self.unit(-12.0, 6.0)),
            4 => -self.unit(0.0, 1e6),
            // Raw bits: NaN, infinities (must give errors, not panics), subnormals; finite values
            // are kept within the scenario format's bound on lengths, `MAX_LENGTH_M` = 1e6 m
            // (beyond about 1e100 the quality overflows and `H` becomes NaN: see fuzz/README.md).
            5 => {
                let mut b = [0u8; 8];
                for x in &mut b {
                    *x = self.u8();
                }
                let v = f64::from_le_bytes(b);
                if v.is_finite() { v.clamp(-1e6, 1e6) } else { v }
            }
            _ => self.unit(lo, hi),
        }
    }

    fn done(&self) -> bool {
        self.pos >= self.data.len()
    }
}

fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

/// The fixed regions: a 10 m square, the paper's concave region scaled to 10 m, a square with a
/// hole, an L with a 1e-3 m corridor.
pub fn region(k: u8) -> Region {
    let ring = |v: &[(f64, f64)]| v.iter().map(|&(x, y)| c(x, y)).collect::<Vec<_>>();
    let r = match k % 4 {
        0 => Region::new(
            ring(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]),
            vec![],
        ),
        1 => Region::new(
            ring(&[
                (0.0, 0.0),
                (0.0, 10.0),
                (10.0, 10.0),
                (10.0, 7.0),
                (5.0, 7.0),
                (5.0, 3.0),
                (10.0, 3.0),
                (10.0, 0.0),
            ]),
            vec![],
        ),
        2 => Region::new(
            ring(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]),
            vec![ring(&[(4.0, 4.0), (6.0, 4.0), (6.0, 6.0), (4.0, 6.0)])],
        ),
        _ => Region::new(
            ring(&[
                (0.0, 0.0),
                (10.0, 0.0),
                (10.0, 0.001),
                (0.001, 0.001),
                (0.001, 10.0),
                (0.0, 10.0),
            ]),
            vec![],
        ),
    };
    r.expect("the fixed regions are valid")
}

fn camera(flags: u8) -> PtzCamera {
    PtzCamera {
        limits: PtzLimits {
            z_min_m: 0.3,
            z_max_m: 2.3,
            tilt_max_rad: 30f64.to_radians(),
            half_fov_min_rad: 15f64.to_radians(),
            half_fov_max_rad: 35f64.to_radians(),
        },
        footprint: if flags & 2 == 0 {
            FootprintModel::Paper
        } else {
            FootprintModel::Exact
        },
        erosion: if flags & 4 == 0 {
            ErosionMode::Paper
        } else {
            ErosionMode::Exact
        },
    }
}

/// Up to this many agents are decoded (more bytes are ignored).
const MAX_FUZZ_AGENTS: usize = 8;

/// A decoded `partition` input.
#[derive(Debug, Clone)]
pub struct PartitionCase {
    /// Which fixed region ([`region`]).
    pub region: u8,
    /// The density.
    pub density: Density,
    /// The agents, with their sensor.
    pub swarm: FuzzSwarm,
}

/// The agents of a [`PartitionCase`].
#[derive(Debug, Clone)]
pub enum FuzzSwarm {
    /// PTZ cameras.
    Ptz(PtzCamera, Vec<PtzAgent>),
    /// Disk sensors.
    Disk(DiskPartitionKind, Vec<DiskAgent>),
}

/// Decodes bytes into a swarm over one of the fixed regions.
pub fn decode_partition(data: &[u8]) -> PartitionCase {
    let mut b = Bytes { data, pos: 0 };
    let flags = b.u8();
    let region = b.u8() % 4;
    let density = if flags & 8 == 0 {
        Density::Uniform
    } else {
        match Gaussian::new(
            c(b.unit(-5.0, 15.0), b.unit(-5.0, 15.0)),
            [[b.unit(0.01, 20.0), 0.0], [0.0, b.unit(0.01, 20.0)]],
        ) {
            Ok(g) => Density::Gaussian(g),
            Err(_) => Density::Uniform,
        }
    };
    let swarm = if flags & 1 == 0 {
        let mut agents = Vec::new();
        while !b.done() && agents.len() < MAX_FUZZ_AGENTS {
            agents.push(PtzAgent {
                pose: PtzPose {
                    q: c(b.value(-2.0, 12.0), b.value(-2.0, 12.0)),
                    z_m: b.value(0.0, 3.0),
                    pan_rad: b.value(-7.0, 7.0),
                    tilt_rad: b.value(-1.2, 1.2),
                    half_fov_rad: b.value(0.0, 1.2),
                },
                uncertainty: Uncertainty {
                    horizontal_m: b.value(0.0, 0.5),
                    vertical_m: b.value(0.0, 0.5),
                },
            });
        }
        FuzzSwarm::Ptz(camera(flags), agents)
    } else {
        let kind = if flags & 2 == 0 {
            DiskPartitionKind::Gv
        } else {
            DiskPartitionKind::Voronoi
        };
        let mut agents = Vec::new();
        while !b.done() && agents.len() < MAX_FUZZ_AGENTS {
            agents.push(DiskAgent {
                q: c(b.value(-2.0, 12.0), b.value(-2.0, 12.0)),
                radius_m: b.value(0.0, 4.0),
                uncertainty_m: b.value(0.0, 1.0),
            });
        }
        FuzzSwarm::Disk(kind, agents)
    };
    PartitionCase {
        region,
        density,
        swarm,
    }
}

/// Arbitrary agent states in a fixed region through the partition and the gradients.
pub fn partition(data: &[u8]) {
    run_partition(&decode_partition(data));
}

/// Runs one decoded case through the partition and the gradients and checks the results.
pub fn run_partition(case: &PartitionCase) {
    let region = region(case.region);
    let density = &case.density;
    let tol = Tolerance::for_extent(region.extent());
    match &case.swarm {
        FuzzSwarm::Ptz(cam, agents) => {
            let e = evaluate_ptz(&region, density, cam, agents, &tol);
            let g = ptz_gradient(&region, density, cam, agents, &tol);
            assert_eq!(e.is_ok(), g.is_ok(), "evaluation {e:?}, gradient {g:?}");
            if let (Ok(e), Ok(g)) = (e, g) {
                check_evaluation(&e);
                assert_eq!(g.len(), agents.len());
                assert!(g.iter().all(|v| v.is_finite()), "gradient {g:?}");
            }
        }
        FuzzSwarm::Disk(kind, agents) => {
            let e = evaluate_disk(&region, density, agents, *kind, &tol);
            let g = disk_gradient(&region, density, agents, *kind, &tol);
            assert_eq!(e.is_ok(), g.is_ok(), "evaluation {e:?}, gradient {g:?}");
            if let (Ok(e), Ok(g)) = (e, g) {
                check_evaluation(&e);
                assert_eq!(g.len(), agents.len());
                assert!(
                    g.iter().all(|v| v.x.is_finite() && v.y.is_finite()),
                    "gradient {g:?}"
                );
            }
        }
    }
}

/// The invariants every evaluation keeps: finite figures, `H ≥ 0`, coverage in `[0, 1]`, and `H`
/// no larger than the best quality times `∫_Ω φ` (PTZ; qualities exceed 1 outside the camera
/// limits) or than `Σ_i ∫_{C_i^gs} φ` (disks). The slack covers the boolean operations' snapping,
/// which is relative to the region's extent and so largest, relatively, in the 1 mm corridor.
fn check_evaluation(e: &Evaluation) {
    let slack = 1e-4;
    assert!(e.h.is_finite() && e.h >= 0.0, "H = {}", e.h);
    assert!(
        e.coverage.is_finite() && (0.0..=1.0 + slack).contains(&e.coverage),
        "coverage = {}",
        e.coverage
    );
    let best = e
        .agents
        .iter()
        .filter_map(|a| a.quality)
        .fold(1.0, f64::max);
    assert!(
        e.quality_ratio.is_finite() && (0.0..=best * (1.0 + slack)).contains(&e.quality_ratio),
        "quality ratio = {} (best quality {best})",
        e.quality_ratio
    );
    assert!(
        e.neutral_measure.is_finite() && e.neutral_measure >= 0.0,
        "neutral = {}",
        e.neutral_measure
    );
    for a in &e.agents {
        assert!(
            a.cell_measure.is_finite() && a.cell_measure >= 0.0,
            "cell measure {}",
            a.cell_measure
        );
        assert!(
            a.covered_measure.is_finite() && a.covered_measure >= 0.0,
            "covered measure {}",
            a.covered_measure
        );
    }
}
