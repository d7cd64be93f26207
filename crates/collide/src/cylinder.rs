//! When two UAVs' uncertainty cylinders first touch along straight legs (parry3d's time of
//! impact).
//!
//! A UAV's uncertainty set is the vertical cylinder of its horizontal uncertainty disk over its
//! altitude interval `[z − r^z, z + r^z]`. Two UAVs flying straight legs at constant velocity move
//! their cylinders by translation only, so parry's shape cast (`cast_shapes`, GJK-based
//! conservative advancement on the two support maps) gives the first time they touch. parry's
//! cylinders stand along its `y` axis; ours along `z`, so coordinates are swapped at the boundary.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::{self, ShapeCastOptions};
use parry3d_f64::shape::Cylinder as ParryCylinder;

/// How much the cylinders are shrunk, relatively, so that cylinders that only touch are not in
/// contact.
pub const TOUCH_REL: f64 = 1e-9;

/// A vertical cylinder: the disk of radius `radius_m` around `(x, y)` over `[z − h, z + h]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    /// The centre `[x, y, z]`, metres (east, north, up).
    pub centre: [f64; 3],
    /// The horizontal radius `r^q`, metres; non-negative.
    pub radius_m: f64,
    /// Half the height, `r^z`, metres; non-negative.
    pub half_height_m: f64,
}

/// Ours `[x, y, z]` as parry's `(x, z, y)`.
fn v(p: [f64; 3]) -> Vector {
    Vector::new(p[0], p[2], p[1])
}

/// The first time in `[0, duration_s]` at which `a`, moving with velocity `va` (m/s), and `b`,
/// moving with `vb`, overlap (`Some(0.0)` when they already do), or `None`; cylinders that only
/// touch (to a relative [`TOUCH_REL`] of their sizes) do not count. Negative or
/// non-finite radii, heights or durations give `None` only when parry cannot build the shapes; the
/// callers validate them first.
///
/// ```
/// use gvcover_collide::{Cylinder, first_contact};
/// // Two UAVs 10 m apart flying head on at 1 m/s each, radius 0.5: they touch at t = 4.5 s …
/// let a = Cylinder { centre: [0.0, 0.0, 10.0], radius_m: 0.5, half_height_m: 0.2 };
/// let b = Cylinder { centre: [10.0, 0.0, 10.0], ..a };
/// let t = first_contact(&a, [1.0, 0.0, 0.0], &b, [-1.0, 0.0, 0.0], 60.0).unwrap();
/// assert!((t - 4.5).abs() < 1e-6);
/// // … unless one flies 1 m higher: the altitude intervals never meet.
/// let high = Cylinder { centre: [10.0, 0.0, 11.0], ..b };
/// assert_eq!(first_contact(&a, [1.0, 0.0, 0.0], &high, [-1.0, 0.0, 0.0], 60.0), None);
/// ```
pub fn first_contact(
    a: &Cylinder,
    va: [f64; 3],
    b: &Cylinder,
    vb: [f64; 3],
    duration_s: f64,
) -> Option<f64> {
    let ok = |c: &Cylinder| c.radius_m >= 0.0 && c.half_height_m >= 0.0;
    if !(ok(a) && ok(b) && duration_s >= 0.0) {
        return None;
    }
    // Touching is not a contact: the sets are shrunk by a relative 1e-9 (a closed form's `≥`).
    let k = 1.0 - TOUCH_REL;
    let ga = ParryCylinder::new(a.half_height_m * k, a.radius_m * k);
    let gb = ParryCylinder::new(b.half_height_m * k, b.radius_m * k);
    // Relative to `a`'s centre, so that coordinates far from the origin keep their precision.
    let rel = [
        b.centre[0] - a.centre[0],
        b.centre[1] - a.centre[1],
        b.centre[2] - a.centre[2],
    ];
    let pa = Pose::IDENTITY;
    let pb = Pose::from_translation(v(rel));
    // A shape cast with no relative motion finds nothing; an overlap at the start is a contact.
    if query::intersection_test(&pa, &ga, &pb, &gb).is_ok_and(|i| i.intersecting) {
        return Some(0.0);
    }
    let options = ShapeCastOptions::with_max_time_of_impact(duration_s);
    match query::cast_shapes(&pa, v(va), &ga, &pb, v(vb), &gb, options) {
        Ok(Some(hit)) => Some(hit.time_of_impact.max(0.0)),
        _ => None,
    }
}
