//! The smooth reference between successive planned set-points: a quintic polynomial in each axis.
//!
//! A [`Quintic`] starts from the current reference position, velocity and acceleration and ends
//! at the set-point with a given velocity and zero acceleration, so successive segments join
//! with continuous position, velocity and acceleration (the jerk may jump). [`Quintic::plan`]
//! picks the shortest duration, at least a given one, whose peak speed and peak acceleration
//! stay within [`ReferenceLimits`]. After its duration a segment continues at its end velocity
//! with zero acceleration. [`Quintic::brake_within`] brings a moving reference to rest within
//! the caps, and [`Quintic::cruise`] goes from rest to rest at the speed cap, as a ramp, uniform
//! motion and a ramp (quintics too, with `c5 = 0` and, for the uniform motion, `c2 = … = 0`).

use nalgebra::Vector3;

/// The reference at one instant, with the derivatives the controller's feed-forward uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferencePoint {
    /// Position, metres.
    pub position_m: Vector3<f64>,
    /// Velocity, m/s.
    pub velocity_m_s: Vector3<f64>,
    /// Acceleration, m/s².
    pub acceleration_m_s2: Vector3<f64>,
    /// Jerk, m/s³.
    pub jerk_m_s3: Vector3<f64>,
    /// Snap, m/s⁴.
    pub snap_m_s4: Vector3<f64>,
}

impl ReferencePoint {
    /// At rest at `position_m`.
    pub fn at_rest(position_m: Vector3<f64>) -> Self {
        Self {
            position_m,
            velocity_m_s: Vector3::zeros(),
            acceleration_m_s2: Vector3::zeros(),
            jerk_m_s3: Vector3::zeros(),
            snap_m_s4: Vector3::zeros(),
        }
    }
}

/// Caps on the reference's speed and acceleration (magnitudes of the vectors).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceLimits {
    /// Largest speed `|ẋ_d|`, m/s.
    pub max_speed_m_s: f64,
    /// Largest acceleration `|ẍ_d|`, m/s².
    pub max_acceleration_m_s2: f64,
}

/// Peak speed of a rest-to-rest quintic over distance `D` in time `T` is `PEAK_SPEED · D / T`.
pub const REST_TO_REST_PEAK_SPEED: f64 = 15.0 / 8.0;
/// Peak acceleration of a rest-to-rest quintic is `REST_TO_REST_PEAK_ACCELERATION · D / T²`
/// (`10 / √3`).
pub const REST_TO_REST_PEAK_ACCELERATION: f64 = 5.773_502_691_896_258;
/// A [`Quintic::cruise`] ramp to speed `V` lasts `CRUISE_RAMP_DURATION · V / a_max`: the
/// smoothstep velocity `V (3s² − 2s³)` peaks in acceleration at `1.5 V / T`.
pub const CRUISE_RAMP_DURATION: f64 = 1.5;
/// Relative excess over a cap that [`Quintic::plan`] accepts (rounding).
pub const CAP_TOLERANCE: f64 = 1e-9;
/// Factor by which [`Quintic::plan`] lengthens a duration that breaks a cap.
const GROWTH: f64 = 1.25;
/// Lengthenings [`Quintic::plan`] tries before taking the best duration seen (a factor of
/// about 10⁴).
const MAX_GROWTHS: usize = 42;
/// Bisections between the last duration that broke a cap and the first that met both (to
/// `0.25 / 2¹⁶`, about 4·10⁻⁶ of the duration).
const DURATION_BISECTIONS: usize = 16;
/// The duration [`Quintic::plan`] starts from when asked for no minimum, seconds.
pub const SHORTEST_DURATION_S: f64 = 1e-3;
/// Samples of `v·a` (or `a·j`) over a segment in which [`Quintic::peak_speed_m_s`] looks for the
/// sign changes that bracket the maxima.
const PEAK_SAMPLES: usize = 64;
/// Bisections refining each bracketed maximum.
const PEAK_BISECTIONS: usize = 48;

/// One quintic segment `p(t) = Σ cₖ tᵏ`, `0 ≤ t ≤ T`, per axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Quintic {
    coeffs: [Vector3<f64>; 6],
    duration_s: f64,
    end_position_m: Vector3<f64>,
    end_velocity_m_s: Vector3<f64>,
}

impl Quintic {
    /// Standing still at `position_m` (a zero-length segment).
    pub fn hold(position_m: Vector3<f64>) -> Self {
        Self::new(
            &ReferencePoint::at_rest(position_m),
            position_m,
            Vector3::zeros(),
            0.0,
        )
    }

    /// The quintic from `start` (position, velocity, acceleration; jerk and snap ignored) to
    /// `end_position_m` with `end_velocity_m_s` and zero acceleration in `duration_s`.
    ///
    /// A duration that is not positive and finite gives a segment of zero length: it stands at
    /// `end_position_m` (moving on at `end_velocity_m_s`).
    pub fn new(
        start: &ReferencePoint,
        end_position_m: Vector3<f64>,
        end_velocity_m_s: Vector3<f64>,
        duration_s: f64,
    ) -> Self {
        let p0 = start.position_m;
        let v0 = start.velocity_m_s;
        let a0 = start.acceleration_m_s2;
        let (p1, v1) = (end_position_m, end_velocity_m_s);
        let t = duration_s;
        if !(t > 0.0 && t.is_finite()) {
            return Self {
                coeffs: [
                    p1,
                    v1,
                    Vector3::zeros(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                    Vector3::zeros(),
                ],
                duration_s: 0.0,
                end_position_m: p1,
                end_velocity_m_s: v1,
            };
        }
        let (t2, t3) = (t * t, t * t * t);
        let (t4, t5) = (t3 * t, t3 * t2);
        let d = p1 - p0;
        let c3 = (20.0 * d - (8.0 * v1 + 12.0 * v0) * t - 3.0 * a0 * t2) / (2.0 * t3);
        let c4 = (-30.0 * d + (14.0 * v1 + 16.0 * v0) * t + 3.0 * a0 * t2) / (2.0 * t4);
        let c5 = (12.0 * d - 6.0 * (v1 + v0) * t - a0 * t2) / (2.0 * t5);
        Self {
            coeffs: [p0, v0, 0.5 * a0, c3, c4, c5],
            duration_s: t,
            end_position_m: p1,
            end_velocity_m_s: v1,
        }
    }

    /// The shortest segment from `start` to `end_position_m` (with `end_velocity_m_s`) lasting
    /// at least `min_duration_s` whose peak speed and acceleration stay within `limits`.
    ///
    /// The caps are raised to the start speed, the end speed and the start acceleration where
    /// those already exceed them (no segment could do better). From rest to rest the duration
    /// is the closed form `max(T_min, 15 D / 8 v_max, √(5.77 D / a_max))`; otherwise the search
    /// starts at `max(T_min, D / v_max)` (`T_min` at least [`SHORTEST_DURATION_S`]), lengthens by
    /// 25 % until both caps hold,
    /// then bisects back to within 4·10⁻⁶ of the shortest such duration (assuming the caps,
    /// once met, stay met over that last 25 %; the result meets them in any case).
    ///
    /// With zero start acceleration some duration always meets the caps (the start and end
    /// velocity terms stay within the larger of the two speeds, the distance term shrinks as
    /// `1/T`). A start acceleration adds a speed bump growing like `0.065 |a0| T`, and with a
    /// start speed near the cap no single quintic may then meet it: if no duration up to 10⁴
    /// times the first does, the one that exceeds the caps least is taken (a few per cent over
    /// the cap in the worst cases the tests found). [`Quintic::plan_within`] says `None`
    /// instead, and the [`Tracker`](crate::Tracker) then keeps its current segment.
    ///
    /// ```
    /// use gvcover_vehicle::{Quintic, ReferenceLimits, ReferencePoint};
    /// use nalgebra::Vector3;
    /// let limits = ReferenceLimits { max_speed_m_s: 1.0, max_acceleration_m_s2: 10.0 };
    /// let q = Quintic::plan(&ReferencePoint::at_rest(Vector3::zeros()), Vector3::x(), Vector3::zeros(), 0.0, &limits);
    /// assert!((q.duration_s() - 1.875).abs() < 1e-12);
    /// assert!(q.peak_speed_m_s() <= 1.0 + 1e-9);
    /// ```
    pub fn plan(
        start: &ReferencePoint,
        end_position_m: Vector3<f64>,
        end_velocity_m_s: Vector3<f64>,
        min_duration_s: f64,
        limits: &ReferenceLimits,
    ) -> Self {
        Self::search(
            start,
            end_position_m,
            end_velocity_m_s,
            min_duration_s,
            limits,
        )
        .0
    }

    /// [`Quintic::plan`], or `None` if no duration it tries meets the caps.
    pub fn plan_within(
        start: &ReferencePoint,
        end_position_m: Vector3<f64>,
        end_velocity_m_s: Vector3<f64>,
        min_duration_s: f64,
        limits: &ReferenceLimits,
    ) -> Option<Self> {
        let (q, meets_caps) = Self::search(
            start,
            end_position_m,
            end_velocity_m_s,
            min_duration_s,
            limits,
        );
        meets_caps.then_some(q)
    }

    /// The duration search: a segment that meets the caps and `true`, or the one that exceeds
    /// them least and `false`.
    fn search(
        start: &ReferencePoint,
        end_position_m: Vector3<f64>,
        end_velocity_m_s: Vector3<f64>,
        min_duration_s: f64,
        limits: &ReferenceLimits,
    ) -> (Self, bool) {
        let v_max = limits
            .max_speed_m_s
            .max(start.velocity_m_s.norm())
            .max(end_velocity_m_s.norm());
        let a_max = limits
            .max_acceleration_m_s2
            .max(start.acceleration_m_s2.norm());
        let distance_m = (end_position_m - start.position_m).norm();
        let start_at_rest =
            start.velocity_m_s == Vector3::zeros() && start.acceleration_m_s2 == Vector3::zeros();
        let rest_to_rest = start_at_rest && end_velocity_m_s == Vector3::zeros();
        if rest_to_rest && distance_m == 0.0 {
            let q = Self::new(start, end_position_m, end_velocity_m_s, min_duration_s);
            return (q, true);
        }
        let min_duration_s = if min_duration_s > 0.0 && min_duration_s.is_finite() {
            min_duration_s
        } else {
            SHORTEST_DURATION_S
        };
        // From rest to rest the bounds are exact: both peaks are known in closed form.
        let first_s = if rest_to_rest {
            min_duration_s
                .max(REST_TO_REST_PEAK_SPEED * distance_m / v_max)
                .max((REST_TO_REST_PEAK_ACCELERATION * distance_m / a_max).sqrt())
        } else {
            // The mean speed D/T never exceeds the peak, so no duration below D/v_max meets the
            // speed cap: start there, so that the lengthenings below span 10⁴ times a duration
            // that can matter (from a tiny `T_min` they would stop short of any feasible one).
            min_duration_s.max(distance_m / v_max)
        };
        Self::shortest(first_s, v_max, a_max, |duration_s| {
            Self::new(start, end_position_m, end_velocity_m_s, duration_s)
        })
    }

    /// The shortest segment from `start` to rest, with zero acceleration, lasting at least
    /// `min_duration_s` (which bounds its jerk and snap, as it does [`Quintic::plan`]'s), whose
    /// peak speed and acceleration stay within `limits` (raised to the start speed and
    /// acceleration where those exceed them), or `None` if no duration the search tries meets
    /// them.
    ///
    /// Of the quintics that stop in `T`, it takes the one whose velocity is the cubic Hermite
    /// blend of `v0` and `a0` (`c5 = 0`): it stops at `p0 + v0 T / 2 + a0 T² / 12`, and without a
    /// start acceleration its velocity `v0 (1 − 3s² + 2s³)` only shrinks. The duration is searched
    /// as in [`Quintic::plan`], from `max(T_min, |v0| / a_max)` (no shorter stop meets the
    /// acceleration cap).
    /// From rest it is a zero-length segment. It can decline with a start acceleration along a
    /// start velocity near the speed cap, which the speed must then overshoot.
    ///
    /// ```
    /// use gvcover_vehicle::{Quintic, ReferenceLimits, ReferencePoint};
    /// use nalgebra::Vector3;
    /// let limits = ReferenceLimits { max_speed_m_s: 1.0, max_acceleration_m_s2: 2.0 };
    /// let moving = ReferencePoint { velocity_m_s: Vector3::x(), ..ReferencePoint::at_rest(Vector3::zeros()) };
    /// let q = Quintic::brake_within(&moving, 0.2, &limits).unwrap();
    /// // Peak deceleration 1.5 |v0| / T at mid-stop: T = 0.75 s, 0.375 m on.
    /// assert!((q.duration_s() - 0.75).abs() < 1e-5);
    /// assert!((q.end_position_m() - Vector3::new(0.375, 0.0, 0.0)).norm() < 1e-5);
    /// assert!(q.peak_acceleration_m_s2() <= 2.0 + 1e-9);
    /// ```
    pub fn brake_within(
        start: &ReferencePoint,
        min_duration_s: f64,
        limits: &ReferenceLimits,
    ) -> Option<Self> {
        let (p0, v0, a0) = (
            start.position_m,
            start.velocity_m_s,
            start.acceleration_m_s2,
        );
        if v0 == Vector3::zeros() && a0 == Vector3::zeros() {
            return Some(Self::hold(p0));
        }
        let v_max = limits.max_speed_m_s.max(v0.norm());
        let a_max = limits.max_acceleration_m_s2.max(a0.norm());
        let min_duration_s = if min_duration_s > 0.0 && min_duration_s.is_finite() {
            min_duration_s
        } else {
            SHORTEST_DURATION_S
        };
        let first_s = min_duration_s.max(v0.norm() / a_max);
        let (q, meets_caps) = Self::shortest(first_s, v_max, a_max, |t| {
            Self::new(
                start,
                p0 + v0 * (0.5 * t) + a0 * (t * t / 12.0),
                Vector3::zeros(),
                t,
            )
        });
        meets_caps.then_some(q)
    }

    /// Rest to rest from `from_m` to `to_m` along the straight line, cruising at the speed cap
    /// `V` in between: a ramp up to `V`, uniform motion, and the mirrored ramp down, or `None`
    /// if the distance is no longer than the two ramps.
    ///
    /// Each ramp is the quintic whose velocity is the smoothstep `V (3s² − 2s³)` (`c5 = 0`),
    /// lasting `T_a = max(T_min, 1.5 V / a_max)` so that its peak acceleration `1.5 V / T_a` (at
    /// mid-ramp) meets the acceleration cap, over `V T_a / 2`; the speed never exceeds `V`. Over
    /// a distance `D` it takes `D / V + T_a` against the single rest-to-rest quintic's
    /// `15 D / 8 V`: with 1 m/s and 2 m/s², 5.4 s against 8.8 s across a 4.7 m diagonal (the
    /// quintic averages only 8/15 of its peak speed). Positions, velocities and accelerations
    /// join continuously; the jerk jumps at the joins.
    ///
    /// ```
    /// use gvcover_vehicle::{Quintic, ReferenceLimits};
    /// use nalgebra::Vector3;
    /// let limits = ReferenceLimits { max_speed_m_s: 1.0, max_acceleration_m_s2: 2.0 };
    /// let [up, cruise, down] = Quintic::cruise(Vector3::zeros(), 3.0 * Vector3::x(), 0.2, &limits).unwrap();
    /// assert!((up.duration_s() - 0.75).abs() < 1e-12 && (down.duration_s() - 0.75).abs() < 1e-12);
    /// assert!((cruise.duration_s() - 2.25).abs() < 1e-12);
    /// assert!(up.peak_speed_m_s() <= 1.0 + 1e-9 && up.peak_acceleration_m_s2() <= 2.0 + 1e-9);
    /// assert_eq!(down.end_position_m(), 3.0 * Vector3::x());
    /// assert!(Quintic::cruise(Vector3::zeros(), 0.7 * Vector3::x(), 0.2, &limits).is_none());
    /// ```
    pub fn cruise(
        from_m: Vector3<f64>,
        to_m: Vector3<f64>,
        min_duration_s: f64,
        limits: &ReferenceLimits,
    ) -> Option<[Self; 3]> {
        let v = limits.max_speed_m_s;
        let ramp_s = (CRUISE_RAMP_DURATION * v / limits.max_acceleration_m_s2).max(min_duration_s);
        let ramp_m = 0.5 * v * ramp_s;
        let distance_m = (to_m - from_m).norm();
        let cruise_s = (distance_m - 2.0 * ramp_m) / v;
        if !(cruise_s > 0.0 && cruise_s.is_finite()) {
            return None;
        }
        let u = (to_m - from_m) / distance_m;
        let up = Self::new(
            &ReferencePoint::at_rest(from_m),
            from_m + u * ramp_m,
            u * v,
            ramp_s,
        );
        let cruise = Self::new(&up.sample(ramp_s), to_m - u * ramp_m, u * v, cruise_s);
        let down = Self::new(&cruise.sample(cruise_s), to_m, Vector3::zeros(), ramp_s);
        Some([up, cruise, down])
    }

    /// The shortest duration from `first_s` at which `build`'s segment meets the caps `v_max`
    /// and `a_max`: lengthen by 25 % until it does, then bisect back. The segment and `true`,
    /// or the one that exceeds the caps least and `false`.
    fn shortest(first_s: f64, v_max: f64, a_max: f64, build: impl Fn(f64) -> Self) -> (Self, bool) {
        let excess = |duration_s: f64| {
            let q = build(duration_s);
            let e = (q.peak_speed_m_s() / v_max).max(q.peak_acceleration_m_s2() / a_max);
            (e, q)
        };
        let (e, q) = excess(first_s);
        if e <= 1.0 + CAP_TOLERANCE {
            return (q, true);
        }
        let mut best = (e, q);
        let mut lo_s = first_s;
        for _ in 0..MAX_GROWTHS {
            let hi_s = lo_s * GROWTH;
            let (e, q) = excess(hi_s);
            if e <= 1.0 + CAP_TOLERANCE {
                // Bisect back toward the shortest feasible duration, keeping `hi` feasible.
                let (mut lo, mut hi, mut feasible) = (lo_s, hi_s, q);
                for _ in 0..DURATION_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    let (e, q) = excess(mid);
                    if e <= 1.0 + CAP_TOLERANCE {
                        hi = mid;
                        feasible = q;
                    } else {
                        lo = mid;
                    }
                }
                return (feasible, true);
            }
            if e < best.0 {
                best = (e, q);
            }
            lo_s = hi_s;
        }
        (best.1, false)
    }

    /// The segment's duration `T`, seconds.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The set-point the segment ends at, metres.
    pub fn end_position_m(&self) -> Vector3<f64> {
        self.end_position_m
    }

    /// The velocity the segment ends with, m/s.
    pub fn end_velocity_m_s(&self) -> Vector3<f64> {
        self.end_velocity_m_s
    }

    /// The reference `t` seconds after the segment's start: the polynomial on `[0, T]`, its
    /// start before, and uniform motion at the end velocity after `T`.
    pub fn sample(&self, t_s: f64) -> ReferencePoint {
        if !(t_s < self.duration_s) {
            let after_s = if t_s.is_finite() {
                t_s - self.duration_s
            } else {
                0.0
            };
            return ReferencePoint {
                position_m: self.end_position_m + self.end_velocity_m_s * after_s,
                velocity_m_s: self.end_velocity_m_s,
                ..ReferencePoint::at_rest(Vector3::zeros())
            };
        }
        self.polynomial(t_s.max(0.0))
    }

    /// The largest speed `|ṗ(t)|` on `[0, T]`: the endpoints and every maximum of `|ṗ|²`,
    /// bracketed by a sign change of `ṗ·p̈` on a grid of 64 intervals and refined by bisection.
    pub fn peak_speed_m_s(&self) -> f64 {
        self.peak(|r| r.velocity_m_s, |r| r.acceleration_m_s2)
    }

    /// The largest acceleration `|p̈(t)|` on `[0, T]`, found as [`Quintic::peak_speed_m_s`]
    /// with `p̈·p⃛`.
    pub fn peak_acceleration_m_s2(&self) -> f64 {
        self.peak(|r| r.acceleration_m_s2, |r| r.jerk_m_s3)
    }

    /// `max |f(t)|` over `[0, T]` given `f` and its derivative `g`.
    fn peak(
        &self,
        f: impl Fn(&ReferencePoint) -> Vector3<f64>,
        g: impl Fn(&ReferencePoint) -> Vector3<f64>,
    ) -> f64 {
        let t_end = self.duration_s;
        let value = |t: f64| f(&self.polynomial(t)).norm();
        // Half the derivative of |f|².
        let slope = |t: f64| {
            let r = self.polynomial(t);
            f(&r).dot(&g(&r))
        };
        let mut peak = value(0.0).max(value(t_end));
        if !(t_end > 0.0) {
            return peak;
        }
        let h = t_end / PEAK_SAMPLES as f64;
        let mut t_prev = 0.0;
        let mut s_prev = slope(0.0);
        for i in 1..=PEAK_SAMPLES {
            let t = if i == PEAK_SAMPLES {
                t_end
            } else {
                i as f64 * h
            };
            let s = slope(t);
            if s_prev > 0.0 && s <= 0.0 {
                let (mut lo, mut hi) = (t_prev, t);
                for _ in 0..PEAK_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    if slope(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                peak = peak.max(value(lo)).max(value(hi));
            }
            peak = peak.max(value(t));
            t_prev = t;
            s_prev = s;
        }
        peak
    }

    /// The polynomial and its derivatives at `t`, clamped to `[0, T]` (at `t = T` it is the
    /// polynomial's own value, not the exact end state [`Quintic::sample`] gives there).
    fn polynomial(&self, t_s: f64) -> ReferencePoint {
        let t = t_s.clamp(0.0, self.duration_s);
        let [c0, c1, c2, c3, c4, c5] = &self.coeffs;
        ReferencePoint {
            position_m: c0 + (c1 + (c2 + (c3 + (c4 + c5 * t) * t) * t) * t) * t,
            velocity_m_s: c1 + (2.0 * c2 + (3.0 * c3 + (4.0 * c4 + 5.0 * c5 * t) * t) * t) * t,
            acceleration_m_s2: 2.0 * c2 + (6.0 * c3 + (12.0 * c4 + 20.0 * c5 * t) * t) * t,
            jerk_m_s3: 6.0 * c3 + (24.0 * c4 + 60.0 * c5 * t) * t,
            snap_m_s4: 24.0 * c4 + 120.0 * c5 * t,
        }
    }
}
