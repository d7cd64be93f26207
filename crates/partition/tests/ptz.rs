//! The PTZ quality partition.

use gvcover_geometry::boolean::{contains_point, intersection, multi_area};
use gvcover_geometry::{Coord, Density, Gaussian, Tolerance};
use gvcover_partition::{PtzAgent, evaluate_ptz};
use gvcover_sensing::{PtzCamera, PtzPose, Uncertainty, guaranteed_footprint, quality};
use proptest::prelude::*;

use crate::common::{SplitMix, c, concave, paper_camera, random_region, square};

fn table2() -> Vec<PtzAgent> {
    [
        (0.6, 1.0),
        (0.5, 1.0),
        (1.0, 1.0),
        (1.5, 1.0),
        (2.0, 1.0),
        (2.5, 1.0),
    ]
    .iter()
    .map(|&(x, y)| PtzAgent {
        pose: PtzPose {
            q: c(x, y),
            z_m: 0.5,
            pan_rad: 0.0,
            tilt_rad: 0.0,
            half_fov_rad: 20f64.to_radians(),
        },
        uncertainty: Uncertainty {
            horizontal_m: 0.05,
            vertical_m: 0.05,
        },
    })
    .collect()
}

#[test]
fn paper_start_has_one_tie_between_the_two_overlapping_agents() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let e = evaluate_ptz(&region, &Density::Uniform, &paper_camera(), &table2(), &tol).unwrap();
    // All six start with equal quality; only agents 1 and 2 (0.1 m apart) overlap.
    assert_eq!(e.ties.len(), 1);
    assert_eq!(e.ties[0].agents, vec![0, 1]);
    let cells: f64 = e.agents.iter().map(|a| a.cell_measure).sum();
    let sum = cells + e.ties[0].measure + e.neutral_measure;
    assert!((sum - 36.0).abs() < 1e-7 * 36.0, "{sum}");
    // Nadir footprints at z ± r^z eroded by r^q: the low one is the smaller disk,
    // radius 0.45 tan 20° − 0.05, so each guaranteed footprint is that disk.
    let r = 0.45 * 20f64.to_radians().tan() - 0.05;
    let disk = std::f64::consts::PI * r * r;
    assert!((e.agents[5].cell_measure - disk).abs() < 1e-4 * disk);
    // Coverage: the union of six such disks, two of which overlap.
    let d = 0.1;
    let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
    let union = 6.0 * disk - lens;
    assert!(
        (e.coverage * 36.0 - union).abs() < 1e-4 * union,
        "{} vs {}",
        e.coverage * 36.0,
        union
    );
    assert!((e.ties[0].measure - lens).abs() < 1e-3 * lens);
}

#[test]
fn the_better_agent_takes_the_overlap() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let mut agents = table2();
    agents[1].pose.half_fov_rad = 18f64.to_radians(); // closer to δ_min: better quality
    let e = evaluate_ptz(&region, &Density::Uniform, &paper_camera(), &agents, &tol).unwrap();
    assert!(e.ties.is_empty());
    let f = |k: usize| e.agents[k].quality.unwrap();
    assert!(f(1) > f(0));
    // Agent 1 keeps its whole guaranteed footprint; agent 0 loses the overlap.
    let g1 = polygon_area(&e.agents[1].guaranteed_footprint.ring(&tol));
    assert!((e.agents[1].cell_measure - g1).abs() < 1e-7 * g1);
    let g0 = polygon_area(&e.agents[0].guaranteed_footprint.ring(&tol));
    assert!(e.agents[0].cell_measure < g0 - 1e-3);
}

#[test]
fn footprint_outside_the_region_gets_an_empty_cell() {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let mut agents = table2();
    agents[3].pose.q = c(20.0, 20.0);
    let e = evaluate_ptz(&region, &Density::Uniform, &paper_camera(), &agents, &tol).unwrap();
    assert!(e.agents[3].cell.0.is_empty());
    assert_eq!(e.agents[3].cell_measure, 0.0);
    assert_eq!(e.agents.len(), 6);
}

#[test]
fn concave_region_clips_cells() {
    let region = concave();
    let tol = Tolerance::for_extent(region.extent());
    let mut agents = table2();
    // Put agent 4 over the notch corner at (2.5, 2.5): part of its footprint is outside Ω.
    agents[4].pose.q = c(2.6, 2.5);
    agents[4].pose.z_m = 2.0;
    let e = evaluate_ptz(&region, &Density::Uniform, &paper_camera(), &agents, &tol).unwrap();
    let g = polygon_area(&e.agents[4].guaranteed_footprint.ring(&tol));
    assert!(
        e.agents[4].cell_measure < 0.7 * g,
        "{} of {}",
        e.agents[4].cell_measure,
        g
    );
    let cells: f64 = e.agents.iter().map(|a| a.cell_measure).sum::<f64>()
        + e.ties.iter().map(|t| t.measure).sum::<f64>();
    assert!((cells + e.neutral_measure - region.area()).abs() < 1e-7 * region.area());
}

fn polygon_area(ring: &[Coord<f64>]) -> f64 {
    gvcover_geometry::signed_area(ring)
}

fn camera() -> PtzCamera {
    paper_camera()
}

/// Random PTZ swarms over `[0, 10]²` within the camera's limits.
fn swarm() -> impl Strategy<Value = Vec<PtzAgent>> {
    let l = camera().limits;
    proptest::collection::vec(
        (
            0.0..10.0f64,
            0.0..10.0f64,
            l.z_min_m + 0.05..l.z_max_m - 0.05,
            -3.2..3.2f64,
            -l.tilt_max_rad..l.tilt_max_rad,
            l.half_fov_min_rad..l.half_fov_max_rad,
            0.0..0.1f64,
            0.0..0.05f64,
        ),
        2..9,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(x, y, z, pan, tilt, fov, rq, rz)| PtzAgent {
                pose: PtzPose {
                    q: c(x, y),
                    z_m: z,
                    pan_rad: pan,
                    tilt_rad: tilt,
                    half_fov_rad: fov,
                },
                uncertainty: Uncertainty {
                    horizontal_m: rq,
                    vertical_m: rz,
                },
            })
            .collect()
    })
}

fn density() -> impl Strategy<Value = Density> {
    prop_oneof![
        Just(Density::Uniform),
        (
            2.0..8.0f64,
            2.0..8.0f64,
            0.5..4.0f64,
            -0.5..0.5f64,
            0.5..4.0f64
        )
            .prop_map(|(mx, my, a, rho, b)| {
                let off = rho * (a * b).sqrt();
                Density::Gaussian(Gaussian::new(c(mx, my), [[a, off], [off, b]]).unwrap())
            }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn quality_partition_is_a_partition(region in random_region(), agents in swarm(), density in density()) {
        let tol = Tolerance::for_extent(region.extent());
        let e = evaluate_ptz(&region, &density, &camera(), &agents, &tol).unwrap();
        let slack = 1e-7 * region.area();
        for (i, a) in e.agents.iter().enumerate() {
            // The measure taken with the cell is the cell's.
            prop_assert_eq!(a.cell_measure, density.integrate(&a.cell), "agent {}", i);
        }
        for i in 0..agents.len() {
            for j in i + 1..agents.len() {
                let overlap = multi_area(&intersection(&e.agents[i].cell, &e.agents[j].cell));
                prop_assert!(overlap <= slack, "W_{i} and W_{j} overlap by {overlap}");
            }
            for t in &e.ties {
                let overlap = multi_area(&intersection(&e.agents[i].cell, &t.region));
                prop_assert!(overlap <= slack, "W_{i} and tie {:?} overlap by {overlap}", t.agents);
            }
        }
        let total: f64 = e.agents.iter().map(|a| a.cell_measure).sum::<f64>()
            + e.ties.iter().map(|t| t.measure).sum::<f64>()
            + e.neutral_measure;
        prop_assert!((total - e.region_measure).abs() <= 1e-7 * e.region_measure.max(1e-3),
            "cells + ties + neutral = {total}, region measure {}", e.region_measure);
    }

    #[test]
    fn objective_matches_monte_carlo(region in random_region(), agents in swarm(), density in density(), seed in any::<u64>()) {
        let tol = Tolerance::for_extent(region.extent());
        let cam = camera();
        let e = evaluate_ptz(&region, &density, &cam, &agents, &tol).unwrap();
        // Independent estimate: H = ∫_Ω max_{i : q ∈ C_i^gs} f_i φ, with exact membership tests.
        let gs: Vec<_> = agents.iter().map(|a| guaranteed_footprint(&cam, &a.pose, &a.uncertainty, &tol).unwrap()).collect();
        let fs: Vec<f64> = agents.iter().map(|a| quality(&cam.limits, &a.pose, &a.uncertainty).unwrap()).collect();
        let (min, max) = region.bounds();
        let box_area = (max.x - min.x) * (max.y - min.y);
        let n = 40_000;
        let mut rng = SplitMix(seed);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let p = c(min.x + (max.x - min.x) * rng.next_f64(), min.y + (max.y - min.y) * rng.next_f64());
            let v = if region.contains(p) {
                let best = (0..agents.len()).filter(|&i| gs[i].contains(p)).map(|i| fs[i]).fold(0.0, f64::max);
                best * density.value(p) * box_area
            } else { 0.0 };
            sum += v;
            sum2 += v * v;
        }
        let mean = sum / n as f64;
        // The sample's standard error is unreliable when few samples hit the covered set (it is 0
        // with no hit, though a small covered set may simply have been missed): floor it at the
        // standard error of a set hit with probability 3/n (the rule of three), at the largest
        // value the integrand can take.
        let peak = density.sup();
        let v_max = fs.iter().copied().fold(0.0, f64::max) * peak * box_area;
        let rare = v_max * 3f64.sqrt() / n as f64;
        let sd = ((sum2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt().max(rare);
        // Five standard errors, plus the flattening bias (polygons are inscribed).
        prop_assert!((e.h - mean).abs() <= 5.0 * sd + 1e-4 * e.h.abs() + 1e-12, "H {} vs Monte Carlo {} ± {}", e.h, mean, sd);
    }

    #[test]
    fn cells_agree_with_exact_membership(region in random_region(), agents in swarm(), seed in any::<u64>()) {
        let tol = Tolerance::for_extent(region.extent());
        let cam = camera();
        let e = evaluate_ptz(&region, &Density::Uniform, &cam, &agents, &tol).unwrap();
        let gs: Vec<_> = agents.iter().map(|a| guaranteed_footprint(&cam, &a.pose, &a.uncertainty, &tol).unwrap()).collect();
        let fs: Vec<f64> = agents.iter().map(|a| quality(&cam.limits, &a.pose, &a.uncertainty).unwrap()).collect();
        let mut rng = SplitMix(seed);
        let (min, max) = region.bounds();
        let near_boundary = |p: Coord<f64>| {
            gs.iter().filter_map(|g| g.shapes.as_ref()).any(|s| {
                s.iter().any(|shape| {
                    let b = shape.base();
                    shape.region().level(p).abs() * b.a.min(b.b) <= 4.0 * tol.chord_m
                })
            })
        };
        for _ in 0..3000 {
            let p = c(min.x + (max.x - min.x) * rng.next_f64(), min.y + (max.y - min.y) * rng.next_f64());
            let covering: Vec<usize> = (0..agents.len()).filter(|&i| gs[i].contains(p)).collect();
            let best = covering.iter().map(|&i| fs[i]).fold(f64::MIN, f64::max);
            let top: Vec<usize> = covering.iter().copied().filter(|&i| best - fs[i] <= tol.quality).collect();
            let inside = region.contains(p);
            for i in 0..agents.len() {
                let exact = inside && top == [i];
                let poly = contains_point(&e.agents[i].cell, p);
                prop_assert!(exact == poly || near_boundary(p), "W_{i} at {p:?}: exact {exact}, polygon {poly}");
            }
        }
    }
}
