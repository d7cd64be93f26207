//! first_contact (parry3d) against the closed form: two cylinders in uniform motion touch when
//! the horizontal distance is below the radius sum and the vertical one below the half-height
//! sum at the same time; each condition holds on an interval of time.

use gvcover_collide::{Cylinder, first_contact};
use proptest::prelude::*;

/// The interval of `t ∈ [0, t_max]` where `|p + t v| ≤ r` (2-D), if any.
fn horizontal_window(p: [f64; 2], v: [f64; 2], r: f64, t_max: f64) -> Option<(f64, f64)> {
    let a = v[0] * v[0] + v[1] * v[1];
    let b = 2.0 * (p[0] * v[0] + p[1] * v[1]);
    let c = p[0] * p[0] + p[1] * p[1] - r * r;
    if a == 0.0 {
        return (c <= 0.0).then_some((0.0, t_max));
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let (t0, t1) = (
        (-b - disc.sqrt()) / (2.0 * a),
        (-b + disc.sqrt()) / (2.0 * a),
    );
    let (lo, hi) = (t0.max(0.0), t1.min(t_max));
    (lo <= hi).then_some((lo, hi))
}

/// The interval where `|z + t w| ≤ h`.
fn vertical_window(z: f64, w: f64, h: f64, t_max: f64) -> Option<(f64, f64)> {
    if w == 0.0 {
        return (z.abs() <= h).then_some((0.0, t_max));
    }
    let (t0, t1) = ((-h - z) / w, (h - z) / w);
    let (lo, hi) = (t0.min(t1).max(0.0), t0.max(t1).min(t_max));
    (lo <= hi).then_some((lo, hi))
}

fn closed_form(a: &Cylinder, va: [f64; 3], b: &Cylinder, vb: [f64; 3], t_max: f64) -> Option<f64> {
    let p = [b.centre[0] - a.centre[0], b.centre[1] - a.centre[1]];
    let v = [vb[0] - va[0], vb[1] - va[1]];
    let h = horizontal_window(p, v, a.radius_m + b.radius_m, t_max)?;
    let z = vertical_window(
        b.centre[2] - a.centre[2],
        vb[2] - va[2],
        a.half_height_m + b.half_height_m,
        t_max,
    )?;
    let (lo, hi) = (h.0.max(z.0), h.1.min(z.1));
    (lo <= hi).then_some(lo)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// parry3d's time of impact is the closed form's first contact (to 1e-6 of the leg), and both
    /// agree on whether there is one, for legs that do not graze (the closed form's windows are
    /// either empty or at least 1 % of the leg long).
    #[test]
    fn time_of_impact_matches_the_closed_form(
        b in (-20.0f64..20.0, -20.0f64..20.0, -3.0f64..3.0),
        vb in (-2.0f64..2.0, -2.0f64..2.0, -0.3f64..0.3),
        va in (-2.0f64..2.0, -2.0f64..2.0, -0.3f64..0.3),
        radii in (0.05f64..1.0, 0.05f64..1.0, 0.0f64..0.5, 0.0f64..0.5),
        origin in prop_oneof![Just([0.0, 0.0, 10.0]), Just([4.0e5, -2.0e5, 120.0])],
    ) {
        let t_max = 20.0;
        let a = Cylinder { centre: origin, radius_m: radii.0, half_height_m: radii.2 };
        let bc = Cylinder {
            centre: [origin[0] + b.0, origin[1] + b.1, origin[2] + b.2],
            radius_m: radii.1,
            half_height_m: radii.3,
        };
        let (va, vb) = ([va.0, va.1, va.2], [vb.0, vb.1, vb.2]);
        let want = closed_form(&a, va, &bc, vb, t_max);
        // Skip grazing cases, where a window is shorter than 1 % of the leg: a test of the query,
        // not of rounding at tangency.
        let shrunk = |k: f64| {
            let a2 = Cylinder { radius_m: a.radius_m * k, half_height_m: a.half_height_m * k, ..a };
            let b2 = Cylinder { radius_m: bc.radius_m * k, half_height_m: bc.half_height_m * k, ..bc };
            closed_form(&a2, va, &b2, vb, t_max)
        };
        prop_assume!(want.is_none() == shrunk(1.02).is_none() && want.is_none() == shrunk(0.98).is_none());
        let got = first_contact(&a, va, &bc, vb, t_max);
        match (got, want) {
            (None, None) => {}
            (Some(g), Some(w)) => prop_assert!((g - w).abs() <= 1e-6 * t_max, "{g} vs {w}"),
            _ => prop_assert!(false, "parry {got:?}, closed form {want:?}"),
        }
    }
}

#[test]
fn stacked_uavs_with_disjoint_altitude_intervals_never_touch() {
    let low = Cylinder {
        centre: [0.0, 0.0, 1.0],
        radius_m: 0.3,
        half_height_m: 0.1,
    };
    let high = Cylinder {
        centre: [0.0, 0.0, 1.25],
        radius_m: 0.3,
        half_height_m: 0.1,
    };
    assert_eq!(
        first_contact(&low, [0.5, 0.0, 0.0], &high, [0.0, 0.0, 0.0], 10.0),
        None
    );
    let touching = Cylinder {
        centre: [0.0, 0.0, 1.15],
        ..high
    };
    assert_eq!(
        first_contact(&low, [0.0; 3], &touching, [0.0; 3], 10.0),
        Some(0.0)
    );
}
