//! Seeded draws of true positions inside an agent's uncertainty set, shared by `gvcover verify`
//! and noisy runs.
//!
//! The uncertainty set of an agent is the disk of radius `r^q` around its nominal ground position
//! times the altitude interval `[z − r^z, z + r^z]`. A [`Distribution`] draws an offset inside it:
//! uniformly (area-uniform in the disk, uniform in the interval), or as a normal distribution
//! truncated to the set (our choice of spread: standard deviation `r/2` on each axis, so the
//! truncation removes `e^{-2}` ≈ 13.5 % of the horizontal mass and 4.6 % of the vertical one;
//! truncation by rejection, which keeps the draw exactly the conditional distribution).
//!
//! The generator is SplitMix64 (Steele, Lea and Flood, 2014): tiny, fast, and good enough for
//! Monte-Carlo positions. Every stream is a pure function of `(seed, stream index)`
//! ([`Rng::stream`]), so samples drawn in parallel are the same whatever the number of threads.

use std::f64::consts::TAU;

/// How a true position is drawn in the uncertainty set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Distribution {
    /// Uniform in the disk and in the altitude interval (the default).
    #[default]
    Uniform,
    /// A normal distribution with standard deviation `r/2` on each axis, truncated to the set.
    Gaussian,
}

impl Distribution {
    /// The name used on the command line and in files: `uniform` or `gaussian`.
    pub fn name(self) -> &'static str {
        match self {
            Distribution::Uniform => "uniform",
            Distribution::Gaussian => "gaussian",
        }
    }
}

/// A SplitMix64 generator.
#[derive(Debug, Clone)]
pub struct Rng {
    state: u64,
}

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// The generator for stream `index` of `seed`: distinct streams for distinct indices, the
    /// same numbers for the same pair on every run and platform.
    pub fn stream(seed: u64, index: u64) -> Self {
        Self {
            state: mix(seed.wrapping_add(GOLDEN)) ^ mix(index.wrapping_mul(GOLDEN).wrapping_add(1)),
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix(self.state)
    }

    /// Uniform in `[0, 1)`, 53 bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal pair (Box–Muller).
    fn normal_pair(&mut self) -> (f64, f64) {
        // 1 − u lies in (0, 1], so the logarithm is finite.
        let r = (-2.0 * (1.0 - self.uniform()).ln()).sqrt();
        let (s, c) = (TAU * self.uniform()).sin_cos();
        (r * c, r * s)
    }

    /// An offset `(dx, dy, dz)` in the uncertainty set of horizontal radius `horizontal_m` and
    /// vertical half-interval `vertical_m`: `dx² + dy² ≤ horizontal_m²`, `|dz| ≤ vertical_m`.
    /// Zero radii give zero offsets.
    pub fn offset(
        &mut self,
        distribution: Distribution,
        horizontal_m: f64,
        vertical_m: f64,
    ) -> [f64; 3] {
        match distribution {
            Distribution::Uniform => {
                let r = horizontal_m * self.uniform().sqrt();
                let (s, c) = (TAU * self.uniform()).sin_cos();
                let dz = vertical_m * (2.0 * self.uniform() - 1.0);
                [r * c, r * s, dz]
            }
            Distribution::Gaussian => {
                // Rejection: each horizontal try is accepted with probability 1 − e^{-2}, each
                // vertical one with about 0.954; the loops end with probability one.
                let (dx, dy) = loop {
                    let (u, v) = self.normal_pair();
                    if u * u + v * v <= 4.0 {
                        break (0.5 * horizontal_m * u, 0.5 * horizontal_m * v);
                    }
                };
                let dz = loop {
                    let (u, _) = self.normal_pair();
                    if u.abs() <= 2.0 {
                        break 0.5 * vertical_m * u;
                    }
                };
                [dx, dy, dz]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_stay_in_the_set_and_streams_are_reproducible() {
        for distribution in [Distribution::Uniform, Distribution::Gaussian] {
            let mut sum = [0.0; 3];
            for i in 0..2000 {
                let o = Rng::stream(7, i).offset(distribution, 0.3, 0.1);
                assert_eq!(o, Rng::stream(7, i).offset(distribution, 0.3, 0.1));
                assert!(o[0].hypot(o[1]) <= 0.3 && o[2].abs() <= 0.1, "{o:?}");
                for k in 0..3 {
                    sum[k] += o[k];
                }
            }
            // Centred: the mean of 2000 draws is within a few standard errors of zero.
            assert!(sum.iter().all(|s| (s / 2000.0).abs() < 0.02), "{sum:?}");
            assert_ne!(
                Rng::stream(7, 0).offset(distribution, 0.3, 0.1),
                Rng::stream(8, 0).offset(distribution, 0.3, 0.1)
            );
        }
    }

    #[test]
    fn uniform_draws_fill_the_disk_by_area() {
        // Area-uniform: a quarter of the draws within half the radius.
        let inner = (0..4000)
            .filter(|&i| {
                let o = Rng::stream(1, i).offset(Distribution::Uniform, 1.0, 0.0);
                o[0].hypot(o[1]) < 0.5
            })
            .count();
        assert!((900..1100).contains(&inner), "{inner}");
    }
}
