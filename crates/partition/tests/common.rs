//! Shared fixtures.

use gvcover_geometry::{Coord, Region};
use gvcover_sensing::{ErosionMode, FootprintModel, PtzCamera, PtzLimits};

pub fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

pub fn square(side: f64) -> Region {
    Region::new(
        vec![c(0.0, 0.0), c(side, 0.0), c(side, side), c(0.0, side)],
        vec![],
    )
    .unwrap()
}

/// The concave region of the paper's case 3.
pub fn concave() -> Region {
    Region::new(
        vec![
            c(0.0, 0.0),
            c(0.0, 5.0),
            c(5.0, 5.0),
            c(5.0, 3.5),
            c(2.5, 3.5),
            c(2.5, 1.5),
            c(5.0, 1.5),
            c(5.0, 0.0),
        ],
        vec![],
    )
    .unwrap()
}

/// The camera of Section 5.2.
pub fn paper_camera() -> PtzCamera {
    PtzCamera {
        limits: PtzLimits {
            z_min_m: 0.3,
            z_max_m: 2.3,
            tilt_max_rad: 30f64.to_radians(),
            half_fov_min_rad: 15f64.to_radians(),
            half_fov_max_rad: 35f64.to_radians(),
        },
        footprint: FootprintModel::Paper,
        erosion: ErosionMode::Paper,
    }
}

/// A small deterministic generator (splitmix64) for Monte Carlo checks.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

use proptest::prelude::*;

/// Random regions in `[0, 10]²`: convex polygons (points on a circle at sorted angles) and
/// star-shaped, generally non-convex ones (random radii at sorted angles).
pub fn random_region() -> impl Strategy<Value = Region> {
    (
        proptest::bool::ANY,
        proptest::collection::vec((0.0..1.0f64, 0.35..1.0f64), 3..10),
    )
        .prop_map(|(convex, spokes)| {
            let n = spokes.len();
            let pts: Vec<Coord<f64>> = spokes
                .iter()
                .enumerate()
                .map(|(k, &(jitter, r))| {
                    let angle = std::f64::consts::TAU * (k as f64 + 0.8 * jitter) / n as f64;
                    let radius = if convex { 5.0 } else { 5.0 * r };
                    c(5.0 + radius * angle.cos(), 5.0 + radius * angle.sin())
                })
                .collect();
            Region::new(pts, vec![]).unwrap()
        })
}
