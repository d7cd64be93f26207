//! Jacobians of a footprint boundary point with respect to the camera state
//! ([`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7), the Jacobians).
//!
//! The footprint at altitude `z'` (either extreme of the vertical uncertainty interval, so
//! `∂z'/∂z = 1`) is the ellipse `γ(t) = c + R(θ) [A cos t, B sin t]` with
//!
//! - `T± = tan(h ± δ)`, `S± = sec²(h ± δ) = 1 + T±²`;
//! - `a = z'/2 (T+ − T−)` along `w = (cos θ, sin θ)`, offset `d = z'/2 (T+ + T−)`, centre
//!   `c = q + d w`;
//! - `b = z' tan δ sqrt(1 + m²)`, `m = (T+ + T−)/2` (paper model) or
//!   `b = z' sin δ / sqrt(cos(h+δ) cos(h−δ))` (exact model);
//! - `A = a − s`, `B = b − s` with `s = r^q` for the paper's erosion and `s = 0` for the base
//!   ellipse of the exact erosion.
//!
//! Differentiating (the shrink `s` is a constant):
//!
//! - `∂γ/∂x = (1, 0)`, `∂γ/∂y = (0, 1)`;
//! - `∂γ/∂z = w d/z' + R(θ) [(a/z') cos t, (b/z') sin t]` (all three lengths are proportional to
//!   `z'`);
//! - `∂γ/∂θ = d w⊥ + R′(θ) [A cos t, B sin t]`, `w⊥ = (−sin θ, cos θ)`, `R′(θ) v = R(θ + π/2) v`;
//! - `∂γ/∂ξ = w ∂d/∂ξ + R(θ) [∂a/∂ξ cos t, ∂b/∂ξ sin t]` for `ξ ∈ {h, δ}`, with
//!   `∂d/∂h = ∂a/∂δ = z'/2 (S+ + S−)`, `∂d/∂δ = ∂a/∂h = z'/2 (S+ − S−)`, and
//!   - paper `b`: `∂b/∂h = z' tan δ · m ∂m/∂h / sqrt(1 + m²)`,
//!     `∂b/∂δ = z' sec² δ sqrt(1 + m²) + z' tan δ · m ∂m/∂δ / sqrt(1 + m²)`, `∂m/∂h = (S+ + S−)/2`,
//!     `∂m/∂δ = (S+ − S−)/2`;
//!   - exact `b`: `∂b/∂h = b (T+ + T−)/2`, `∂b/∂δ = b (cot δ + (T+ − T−)/2)`.
//!
//! The public MATLAB code of the PTZ method adds the footprint centre instead of the offsets in
//! `∂γ/∂z` and `∂γ/∂θ`; the formulas here are derived, and the tests compare every component of the
//! resulting gradient with finite differences of `H`.

use gvcover_geometry::Coord;
use gvcover_sensing::{FootprintModel, PtzPose};

/// Number of state components `ξ = (x, y, z, θ, h, δ)`.
pub const STATE_DIM: usize = 6;

/// The footprint ellipse of one pose at one altitude, with the derivatives of its centre offset and
/// semi-axes with respect to `(z, h, δ)`.
///
/// ```
/// use gvcover_control::FootprintJacobian;
/// use gvcover_control::prelude::*;
/// // Looking straight down with δ = 20° from 2 m: a disk of radius 2 tan 20°, which grows by
/// // tan 20° per metre of altitude and moves with the camera.
/// let pose = PtzPose::from_degrees([0.0, 0.0, 2.0], 0.0, 0.0, 20.0);
/// let j = FootprintJacobian::new(&pose, 2.0, FootprintModel::Paper);
/// let t20 = 20f64.to_radians().tan();
/// assert!((j.a_m - 2.0 * t20).abs() < 1e-15 && (j.b_m - 2.0 * t20).abs() < 1e-15);
/// assert_eq!(j.offset_m, 0.0);
/// assert!((j.d_a[0] - t20).abs() < 1e-15);
/// // ∂γ/∂x and ∂γ/∂y of every boundary point; ∂γ/∂z at t = 0 is radial, tan 20°.
/// let v = j.point_velocity(0.0, 0.0);
/// assert_eq!((v[0], v[1]), (Coord { x: 1.0, y: 0.0 }, Coord { x: 0.0, y: 1.0 }));
/// assert!((v[2].x - t20).abs() < 1e-15 && v[2].y.abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootprintJacobian {
    cos: f64,
    sin: f64,
    /// Offset `d` of the centre from the nadir point along `w`, metres.
    pub offset_m: f64,
    /// Semi-axis `a` along `w` (before any erosion), metres.
    pub a_m: f64,
    /// Semi-axis `b` across `w` (before any erosion), metres.
    pub b_m: f64,
    /// `∂d/∂(z, h, δ)`.
    pub d_offset: [f64; 3],
    /// `∂a/∂(z, h, δ)`.
    pub d_a: [f64; 3],
    /// `∂b/∂(z, h, δ)`.
    pub d_b: [f64; 3],
}

impl FootprintJacobian {
    /// The Jacobian data of the footprint of `pose` at altitude `z_m` (which replaces `pose.z_m`)
    /// with footprint model `model`. The pose must satisfy `|h| + δ < 90°` (callers have checked it
    /// with [`gvcover_sensing::check_pose`]); otherwise the values are not finite.
    pub fn new(pose: &PtzPose, z_m: f64, model: FootprintModel) -> Self {
        let (h, dl) = (pose.tilt_rad, pose.half_fov_rad);
        let (tp, tm) = ((h + dl).tan(), (h - dl).tan());
        let (sp, sm) = (1.0 + tp * tp, 1.0 + tm * tm);
        let half = 0.5 * z_m;
        let offset_m = half * (tp + tm);
        let a_m = half * (tp - tm);
        let d_offset = [offset_m / z_m, half * (sp + sm), half * (sp - sm)];
        let d_a = [a_m / z_m, half * (sp - sm), half * (sp + sm)];
        let (b_m, d_b) = match model {
            FootprintModel::Paper => {
                let m = 0.5 * (tp + tm);
                let root = (1.0 + m * m).sqrt();
                let tan_d = dl.tan();
                let b = z_m * tan_d * root;
                let (dm_dh, dm_dd) = (0.5 * (sp + sm), 0.5 * (sp - sm));
                let sec2 = 1.0 + tan_d * tan_d;
                (
                    b,
                    [
                        b / z_m,
                        z_m * tan_d * m * dm_dh / root,
                        z_m * sec2 * root + z_m * tan_d * m * dm_dd / root,
                    ],
                )
            }
            FootprintModel::Exact => {
                let b = z_m * dl.sin() / ((h + dl).cos() * (h - dl).cos()).sqrt();
                (
                    b,
                    [
                        b / z_m,
                        b * 0.5 * (tp + tm),
                        b * (1.0 / dl.tan() + 0.5 * (tp - tm)),
                    ],
                )
            }
        };
        let (sin, cos) = pose.pan_rad.sin_cos();
        Self {
            cos,
            sin,
            offset_m,
            a_m,
            b_m,
            d_offset,
            d_a,
            d_b,
        }
    }

    /// `∂γ/∂ξ` for `ξ = (x, y, z, θ, h, δ)` at parameter `t` of the ellipse with semi-axes
    /// `(a − shrink, b − shrink)` and this footprint's centre and orientation.
    pub fn point_velocity(&self, t: f64, shrink_m: f64) -> [Coord<f64>; STATE_DIM] {
        let (s, c) = t.sin_cos();
        self.point_velocity_at(s, c, shrink_m)
    }

    /// [`point_velocity`](Self::point_velocity) given `(sin t, cos t)`.
    pub fn point_velocity_at(&self, s: f64, c: f64, shrink_m: f64) -> [Coord<f64>; STATE_DIM] {
        let (ca, cb) = (c * (self.a_m - shrink_m), s * (self.b_m - shrink_m));
        let w = Coord {
            x: self.cos,
            y: self.sin,
        };
        let rot = |u: f64, v: f64| Coord {
            x: self.cos * u - self.sin * v,
            y: self.sin * u + self.cos * v,
        };
        let along = |k: usize| {
            let r = rot(self.d_a[k] * c, self.d_b[k] * s);
            Coord {
                x: w.x * self.d_offset[k] + r.x,
                y: w.y * self.d_offset[k] + r.y,
            }
        };
        // R′(θ) v = R(θ) (−v_y, v_x).
        let spin = rot(-cb, ca);
        let pan = Coord {
            x: -self.sin * self.offset_m + spin.x,
            y: self.cos * self.offset_m + spin.y,
        };
        [
            Coord { x: 1.0, y: 0.0 },
            Coord { x: 0.0, y: 1.0 },
            along(0),
            pan,
            along(1),
            along(2),
        ]
    }
}

/// `∫ ∂γ/∂ξ(t) · (D cos t + E sin t) dt` for every state component `ξ`, in closed form:
/// [`FootprintJacobian::point_velocity`] (at a fixed shrink) is affine in `(cos t, sin t)`, so
/// each product with a normal of that form is a trigonometric polynomial of degree two. With the
/// footprint ellipse's outward normal times its speed, `R(θ) [B cos t, A sin t]`
/// (`D = R(θ) (B, 0)`, `E = R(θ) (0, A)`), this is the boundary term of the PTZ gradient along an
/// arc of constant weight and density.
///
/// ```
/// use gvcover_control::{FootprintJacobian, NormalVelocityIntegral};
/// use gvcover_control::prelude::*;
/// use std::f64::consts::TAU;
/// // Around the whole nadir footprint (radius ρ = z tan δ) the boundary term is the derivative of
/// // its area πρ²: 2π z tan²δ for the altitude, zero for the position.
/// let pose = PtzPose::from_degrees([0.0, 0.0, 2.0], 0.0, 0.0, 20.0);
/// let j = FootprintJacobian::new(&pose, 2.0, FootprintModel::Paper);
/// let (a, b) = (j.a_m, j.b_m);
/// let n = NormalVelocityIntegral::new(&j, 0.0, Coord { x: b, y: 0.0 }, Coord { x: 0.0, y: a });
/// let (end, start) = (n.at(TAU), n.at(0.0));
/// let t20 = 20f64.to_radians().tan();
/// assert!(((end[2] - start[2]) - TAU * 2.0 * t20 * t20).abs() < 1e-12);
/// assert!((end[0] - start[0]).abs() < 1e-12 && (end[1] - start[1]).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalVelocityIntegral {
    /// Per component, the coefficients of `cos t`, `sin t`, `cos² t`, `sin t cos t`, `sin² t`.
    coef: [[f64; 5]; STATE_DIM],
}

impl NormalVelocityIntegral {
    /// The integral of `jacobian`'s point velocities at `shrink_m` against `D cos t + E sin t`.
    pub fn new(jacobian: &FootprintJacobian, shrink_m: f64, d: Coord<f64>, e: Coord<f64>) -> Self {
        // `v(t) = P + Q cos t + S sin t`, read off at three points (exact for an affine map up to
        // rounding of the differences).
        let p = jacobian.point_velocity_at(0.0, 0.0, shrink_m);
        let pc = jacobian.point_velocity_at(0.0, 1.0, shrink_m);
        let ps = jacobian.point_velocity_at(1.0, 0.0, shrink_m);
        let dot = |u: Coord<f64>, v: Coord<f64>| u.x * v.x + u.y * v.y;
        let mut coef = [[0.0; 5]; STATE_DIM];
        for k in 0..STATE_DIM {
            let (q, s) = (pc[k] - p[k], ps[k] - p[k]);
            coef[k] = [
                dot(p[k], d),
                dot(p[k], e),
                dot(q, d),
                dot(q, e) + dot(s, d),
                dot(s, e),
            ];
        }
        Self { coef }
    }

    /// An antiderivative at `t`: the integral over `[t0, t1]` is `at(t1) − at(t0)`.
    pub fn at(&self, t: f64) -> [f64; STATE_DIM] {
        let (s, c) = t.sin_cos();
        let (cc, sc, ss) = (0.5 * (t + s * c), 0.5 * s * s, 0.5 * (t - s * c));
        self.coef.map(|[k_c, k_s, k_cc, k_sc, k_ss]| {
            k_c * s - k_s * c + k_cc * cc + k_sc * sc + k_ss * ss
        })
    }
}

#[cfg(test)]
mod tests {
    use gvcover_geometry::ConvexRegion;
    use gvcover_sensing::footprint_at;

    use super::*;

    fn pose() -> PtzPose {
        PtzPose {
            q: Coord { x: 0.3, y: -0.2 },
            z_m: 1.1,
            pan_rad: 0.7,
            tilt_rad: -0.35,
            half_fov_rad: 0.4,
        }
    }

    fn perturbed(k: usize, e: f64) -> PtzPose {
        let mut p = pose();
        match k {
            0 => p.q.x += e,
            1 => p.q.y += e,
            2 => p.z_m += e,
            3 => p.pan_rad += e,
            4 => p.tilt_rad += e,
            _ => p.half_fov_rad += e,
        }
        p
    }

    /// Every component of `∂γ/∂ξ` against a central difference of the sensing crate's footprint.
    #[test]
    fn point_velocity_matches_finite_differences_of_the_footprint() {
        let shrink = 0.05;
        for model in [FootprintModel::Paper, FootprintModel::Exact] {
            let jac = FootprintJacobian::new(&pose(), pose().z_m, model);
            for t in [0.0, 0.9, 2.0, 3.5, 5.5] {
                let v = jac.point_velocity(t, shrink);
                for (k, vk) in v.iter().enumerate() {
                    let h = 1e-6;
                    let at = |e: f64| {
                        let p = perturbed(k, e);
                        let el = footprint_at(&p, p.z_m, model).unwrap();
                        gvcover_geometry::Ellipse::new(
                            el.center,
                            el.a - shrink,
                            el.b - shrink,
                            el.angle_rad,
                        )
                        .point(t)
                    };
                    let (p1, p0) = (at(h), at(-h));
                    let fd = Coord {
                        x: (p1.x - p0.x) / (2.0 * h),
                        y: (p1.y - p0.y) / (2.0 * h),
                    };
                    assert!(
                        (fd.x - vk.x).abs() < 1e-7 && (fd.y - vk.y).abs() < 1e-7,
                        "{model:?} t {t} component {k}: {vk:?} vs {fd:?}"
                    );
                }
            }
        }
    }
    /// The closed form against Gauss-Legendre quadrature of the point velocities dotted with the
    /// ellipse's normal, for both models, several poses and shrinks, and arcs on either side of
    /// `t = 0` and longer than a turn.
    #[test]
    fn normal_velocity_integral_matches_quadrature() {
        use crate::arcs::GAUSS5;
        let mut checked = 0;
        for model in [FootprintModel::Paper, FootprintModel::Exact] {
            for (pan, tilt, fov, z, shrink) in [
                (0.3, 0.2, 0.5, 20.0, 0.0),
                (-2.1, -0.6, 0.3, 12.0, 0.4),
                (1.0, 0.0, 0.7, 5.0, 1.2),
            ] {
                let pose = PtzPose {
                    q: Coord { x: 1.5, y: -0.7 },
                    z_m: z,
                    pan_rad: pan,
                    tilt_rad: tilt,
                    half_fov_rad: fov,
                };
                let j = FootprintJacobian::new(&pose, z, model);
                let (a, b) = (j.a_m - shrink, j.b_m - shrink);
                let (sn, cs) = pose.pan_rad.sin_cos();
                let rot = |u: f64, v: f64| Coord {
                    x: cs * u - sn * v,
                    y: sn * u + cs * v,
                };
                let (d, e) = (rot(b, 0.0), rot(0.0, a));
                let closed = NormalVelocityIntegral::new(&j, shrink, d, e);
                for (t0, t1) in [(0.1, 0.9), (-2.0, 0.5), (3.0, 9.5), (1e-3, 2e-3)] {
                    let n = 2000;
                    let mut quad = [0.0; STATE_DIM];
                    for m in 0..n {
                        let (x0, x1) = (
                            t0 + (t1 - t0) * m as f64 / n as f64,
                            t0 + (t1 - t0) * (m + 1) as f64 / n as f64,
                        );
                        for &(u, w) in &GAUSS5 {
                            let t = x0 + u * (x1 - x0);
                            let v = j.point_velocity(t, shrink);
                            let (st, ct) = t.sin_cos();
                            let nrm = Coord {
                                x: d.x * ct + e.x * st,
                                y: d.y * ct + e.y * st,
                            };
                            for k in 0..STATE_DIM {
                                quad[k] += w * (x1 - x0) * (v[k].x * nrm.x + v[k].y * nrm.y);
                            }
                        }
                    }
                    let (g0, g1) = (closed.at(t0), closed.at(t1));
                    let scale = quad.iter().map(|v| v.abs()).fold(1e-300, f64::max);
                    for k in 0..STATE_DIM {
                        let c = g1[k] - g0[k];
                        assert!(
                            (c - quad[k]).abs() <= 1e-11 * scale,
                            "{model:?} pose {pan} component {k} on [{t0}, {t1}]: {c} vs {}",
                            quad[k]
                        );
                    }
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 24);
    }
}
