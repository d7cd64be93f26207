//! `gvcover verify`: the guarantee against sampled truth.

use std::path::{Path, PathBuf};
use std::process::Command;

use gvcover_runner::{Distribution, Scenario, Swarm, Verification, VerifyOptions, verify};
use gvcover_sensing::{ErosionMode, FootprintModel, footprint_at, guaranteed_footprint};
use serde_json::Value;

use crate::common::scenarios;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// Every shipped scenario: `scenarios/` and `scenarios/paper/`.
fn shipped() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in [scenarios(), scenarios().join("paper")] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

fn with_models(s: &Scenario, footprint: FootprintModel, erosion: ErosionMode) -> Scenario {
    match s.swarm() {
        Swarm::Ptz { camera, agents } => {
            let mut camera = *camera;
            camera.footprint = footprint;
            camera.erosion = erosion;
            s.with_swarm(Swarm::Ptz {
                camera,
                agents: agents.clone(),
            })
        }
        Swarm::Disk { .. } => s.clone(),
    }
}

fn check(s: &Scenario, samples: u64, seed: u64, distribution: Distribution) -> Verification {
    verify(
        s,
        &VerifyOptions {
            samples,
            seed,
            distribution,
        },
        &|_| (),
    )
    .unwrap()
}

const MODELS: [(FootprintModel, ErosionMode); 4] = [
    (FootprintModel::Paper, ErosionMode::Paper),
    (FootprintModel::Paper, ErosionMode::Exact),
    (FootprintModel::Exact, ErosionMode::Paper),
    (FootprintModel::Exact, ErosionMode::Exact),
];

#[test]
fn the_guarantee_holds_on_every_shipped_scenario_with_both_footprint_and_erosion_models() {
    let files = shipped();
    assert!(files.len() >= 20, "{} shipped scenarios", files.len());
    for file in files {
        let nominal = Scenario::load(&file).unwrap();
        let models: &[_] = match nominal.swarm() {
            Swarm::Ptz { .. } => &MODELS,
            Swarm::Disk { .. } => &MODELS[..1],
        };
        for (m, &(footprint, erosion)) in models.iter().enumerate() {
            let s = with_models(&nominal, footprint, erosion);
            // Both distributions with the paper's models, the uniform one with the others.
            let distributions: &[_] = if m == 0 {
                &[Distribution::Uniform, Distribution::Gaussian]
            } else {
                &[Distribution::Uniform]
            };
            for &distribution in distributions {
                let v = check(&s, 100, 3, distribution);
                let what = format!(
                    "{}: {footprint:?} {erosion:?} {distribution:?}",
                    file.display()
                );
                // The shipped starts are untilted: circular footprints, whose paper erosion is the
                // exact one, so neither erosion model may be violated here.
                assert_eq!(v.violations, 0, "{what}: {v:#?}");
                // Zero where the uncertainty is zero (the Voronoi variants).
                if let Some(m) = v.worst.margin_m {
                    assert!(m >= 0.0, "{what}: margin {m}");
                }
                assert!(
                    v.true_coverage.min >= v.guaranteed_coverage,
                    "{what}: {v:#?}"
                );
                // The mean of equal values (zero uncertainty) may differ from them by rounding.
                let c = v.true_coverage;
                let slack = 1e-12 * c.max;
                assert!(
                    c.min <= c.p05 && c.p05 <= c.mean + slack && c.mean <= c.max + slack,
                    "{what}: {c:?}"
                );
                assert!(v.true_coverage.max <= 1.0 + 1e-12);
            }
        }
    }
}

/// The paper's erosion (both semi-axes shrunk by `r^q`) is larger than the true erosion off the
/// axes of a non-circular footprint: a true position at the edge of the uncertainty disk can then
/// leave part of the "guaranteed" footprint unseen. The exact erosion never can.
#[test]
fn paper_erosion_is_violated_on_eccentric_footprints_and_the_exact_one_is_not() {
    let nominal = Scenario::load(&data("eccentric-footprints.toml")).unwrap();
    for footprint in [FootprintModel::Paper, FootprintModel::Exact] {
        let paper = check(
            &with_models(&nominal, footprint, ErosionMode::Paper),
            1000,
            1,
            Distribution::Uniform,
        );
        assert!(paper.violations > 0, "{footprint:?}: {paper:#?}");
        let depth = -paper.worst.margin_m.unwrap();
        // The deepest possible violation: the true position at distance r^q from the nominal one
        // in the worst direction (no vertical uncertainty here), i.e. r^q minus the distance of
        // the paper's guaranteed footprint to the nominal footprint's boundary.
        let Swarm::Ptz { camera, agents } = nominal.swarm() else {
            unreachable!()
        };
        let mut camera = *camera;
        camera.footprint = footprint;
        camera.erosion = ErosionMode::Paper;
        let tol = gvcover_geometry::Tolerance::for_extent(nominal.region().extent());
        let bound = agents
            .iter()
            .map(|a| {
                let g = guaranteed_footprint(&camera, &a.pose, &a.uncertainty, &tol).unwrap();
                let e = footprint_at(&a.pose, a.pose.z_m, footprint).unwrap();
                let m = gvcover_sensing::margin_in_ellipse(&e, &g.polygon.points).unwrap();
                a.uncertainty.horizontal_m - m.margin_m
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            depth > 0.0 && depth <= bound + 1e-12,
            "{footprint:?}: sampled depth {depth}, bound {bound}"
        );
        // About a millimetre at r^q = 0.25 m on these footprints (docs/model.md).
        assert!(
            (5e-4..2e-3).contains(&bound),
            "{footprint:?}: bound {bound}"
        );
        let exact = check(
            &with_models(&nominal, footprint, ErosionMode::Exact),
            1000,
            1,
            Distribution::Uniform,
        );
        assert_eq!(exact.violations, 0, "{footprint:?}: {exact:#?}");
        assert!(exact.worst.margin_m.unwrap() > 0.0);
    }
}

#[test]
fn verify_is_deterministic_for_a_seed_whatever_the_threads() {
    let s = Scenario::load(&scenarios().join("planning-square.toml")).unwrap();
    let a = check(&s, 300, 11, Distribution::Gaussian);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = one.install(|| check(&s, 300, 11, Distribution::Gaussian));
    assert_eq!(a, b);
    let c = check(&s, 300, 12, Distribution::Gaussian);
    assert_ne!(a.true_coverage, c.true_coverage);
    // The worst sample's true positions lie in the uncertainty sets.
    let Swarm::Ptz { agents, .. } = s.swarm() else {
        unreachable!()
    };
    for (p, agent) in a.worst.positions.iter().zip(agents) {
        let u = agent.uncertainty;
        let d = (p[0] - agent.pose.q.x).hypot(p[1] - agent.pose.q.y);
        assert!(d <= u.horizontal_m && (p[2] - agent.pose.z_m).abs() <= u.vertical_m);
    }
}

fn gvcover(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gvcover"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn gvcover_verify_prints_the_documented_json_and_exit_codes() {
    let square = scenarios().join("planning-square.toml");
    let square = square.to_str().unwrap();
    let out = gvcover(&["verify", square, "--samples", "50", "--seed", "4", "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "samples",
        "seed",
        "violations",
        "guaranteed_coverage",
        "true_coverage",
        "worst",
    ] {
        assert!(v.get(key).is_some(), "no key {key}: {v}");
    }
    for key in ["min", "mean", "p05", "max"] {
        assert!(v["true_coverage"][key].is_f64(), "true_coverage.{key}: {v}");
    }
    assert_eq!(v["samples"], 50);
    assert_eq!(v["seed"], 4);
    assert_eq!(v["violations"], 0);
    assert_eq!(v["worst"]["positions"].as_array().unwrap().len(), 6);

    // A violation: exit 1, the offending sample printed.
    let ecc = data("eccentric-footprints.toml");
    let out = gvcover(&[
        "verify",
        ecc.to_str().unwrap(),
        "--samples",
        "400",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["violations"].as_u64().unwrap() > 0);
    assert_eq!(v["worst"]["violation"], "containment");
    assert!(v["worst"]["margin_m"].as_f64().unwrap() < 0.0);
    assert!(String::from_utf8_lossy(&out.stderr).contains("violate the guarantee"));

    // Invalid input: exit 2.
    for args in [
        vec!["verify", square, "--samples", "0"],
        vec!["verify", square, "--samples", "-3"],
        vec!["verify", square, "--distribution", "cauchy"],
        vec!["verify", "no-such-file.toml"],
    ] {
        let out = gvcover(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!String::from_utf8_lossy(&out.stderr).is_empty());
    }
}
