//! Results scale with the region (issue 5): a scenario whose lengths are all multiplied by `s`
//! (region, positions, altitudes and the altitude range, radii, uncertainties; angles unchanged)
//! gives the same coverage fraction and quality ratio, at the default tolerance
//! (`Tolerance::for_extent`, which scales with the region too).
//!
//! Tolerance of the comparison: `1e-8` absolute on both fractions. In exact arithmetic the scaled
//! computation is the unscaled one times `s` (every tolerance scales, qualities are ratios of
//! lengths); what remains is rounding and the boolean operations' snapping to a grid of about
//! `extent · 2^-27` (relative `7e-9`). Observed when this was written: at most `7.4e-10`
//! (PTZ × 1000, coverage); the differences are printed on failure.

use gvcover_runner::{Scenario, evaluate};

/// The Section 5.2 start (six PTZ cameras of Table 2) over the concave region of case 3, with a
/// Gaussian density, all lengths times `s`.
fn ptz_scenario(s: f64) -> String {
    let l = |v: f64| format!("{:?}", v * s);
    let ring = [
        (0.0, 0.0),
        (0.0, 5.0),
        (5.0, 5.0),
        (5.0, 3.5),
        (2.5, 3.5),
        (2.5, 1.5),
        (5.0, 1.5),
        (5.0, 0.0),
    ]
    .iter()
    .map(|&(x, y)| format!("[{}, {}]", l(x), l(y)))
    .collect::<Vec<_>>()
    .join(", ");
    let mut text = format!(
        "name = \"scaled-ptz\"\n\
         [region]\nouter = [{ring}]\n\
         [density]\nkind = \"gaussian\"\nmean = [{}, {}]\n\
         covariance = [[{}, {}], [{}, {}]]\n\
         [sensor]\nkind = \"ptz\"\naltitude_range = [{}, {}]\ntilt_max_deg = 30.0\n\
         half_fov_range_deg = [15.0, 35.0]\nfootprint = \"exact\"\nerosion = \"exact\"\n\
         [uncertainty]\nhorizontal = {}\nvertical = {}\n",
        l(2.6),
        l(2.0),
        // A covariance is an area: it scales with s².
        l(0.8 * s),
        l(0.1 * s),
        l(0.1 * s),
        l(0.5 * s),
        l(0.3),
        l(2.3),
        l(0.05),
        l(0.05),
    );
    // Varied poses so that footprints overlap, leave Ω and cross the notch.
    let agents = [
        (0.6, 1.0, 0.5, 0.0, 0.0, 20.0),
        (0.5, 1.0, 0.5, 0.0, 0.0, 20.0),
        (1.0, 1.0, 0.8, 40.0, 10.0, 25.0),
        (1.5, 2.5, 1.2, -70.0, 20.0, 30.0),
        (2.4, 2.5, 2.0, 180.0, 5.0, 18.0),
        (4.0, 4.2, 1.0, 90.0, 25.0, 33.0),
    ];
    for (x, y, z, pan, tilt, fov) in agents {
        text += &format!(
            "[[agents]]\nposition = [{}, {}, {}]\npan_deg = {pan:?}\ntilt_deg = {tilt:?}\n\
             half_fov_deg = {fov:?}\n",
            l(x),
            l(y),
            l(z)
        );
    }
    text
}

/// Table 1's six disk sensors with GV cells over a 6 m square with a hole, lengths times `s`.
fn disk_scenario(s: f64) -> String {
    let l = |v: f64| format!("{:?}", v * s);
    let mut text = format!(
        "name = \"scaled-disk\"\n\
         [region]\nouter = [[{0}, {0}], [{1}, {0}], [{1}, {1}], [{0}, {1}]]\n\
         holes = [[[{2}, {2}], [{3}, {2}], [{3}, {3}], [{2}, {3}]]]\n\
         [sensor]\nkind = \"disk\"\n[partition]\nkind = \"gv\"\n",
        l(0.0),
        l(2.0),
        l(1.5),
        l(1.7),
    );
    let agents = [
        (0.3, 0.3, 0.45, 0.1),
        (0.4, 0.8, 0.37, 0.12),
        (0.7, 0.4, 0.49, 0.09),
        (0.8, 0.7, 0.35, 0.05),
        (0.6, 1.3, 0.34, 0.06),
        (1.1, 1.2, 0.7, 0.15),
    ];
    for (x, y, r, u) in agents {
        text += &format!(
            "[[agents]]\nposition = [{}, {}]\nradius = {}\nuncertainty = {{ horizontal = {} }}\n",
            l(x),
            l(y),
            l(r),
            l(u)
        );
    }
    text
}

fn figures(text: &str) -> (f64, f64, f64) {
    let s = Scenario::parse(text, "scaled.toml".as_ref()).unwrap();
    let e = evaluate(&s).unwrap();
    (e.coverage, e.quality_ratio, e.region_area)
}

const SCALE_TOLERANCE: f64 = 1e-8;

#[test]
fn scaled_scenarios_give_the_same_coverage_and_quality_ratio() {
    for (name, make) in [
        ("ptz", ptz_scenario as fn(f64) -> String),
        ("disk", disk_scenario),
    ] {
        let (cov, ratio, area) = figures(&make(1.0));
        // Non-trivial figures, so that agreement means something.
        assert!(cov > 0.05 && cov < 0.95, "{name}: coverage {cov}");
        assert!(ratio > 0.01 && ratio < 1.0, "{name}: quality ratio {ratio}");
        for s in [1e-3, 1e3] {
            let (cov_s, ratio_s, area_s) = figures(&make(s));
            assert!(
                (area_s / (s * s) - area).abs() <= 1e-12 * area,
                "{name} × {s}: area {area_s}"
            );
            assert!(
                (cov_s - cov).abs() <= SCALE_TOLERANCE,
                "{name} × {s}: coverage {cov_s} vs {cov} (difference {:e})",
                cov_s - cov
            );
            assert!(
                (ratio_s - ratio).abs() <= SCALE_TOLERANCE,
                "{name} × {s}: quality ratio {ratio_s} vs {ratio} (difference {:e})",
                ratio_s - ratio
            );
        }
    }
}
