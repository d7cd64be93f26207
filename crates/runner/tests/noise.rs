//! `[noise]`: noisy localisation in runs.

use gvcover_control::localisation::within_uncertainty;
use gvcover_control::{PtzGradient, Velocities, advance_limited, law_by_name};
use gvcover_geometry::Tolerance;
use gvcover_runner::{Scenario, Simulation};
use serde_json::Value;

use crate::common::{run_to, scenarios, scratch};
use crate::validation::assert_names;

/// The shipped noisy run shortened to `duration` s, with `edit` applied to its text.
fn noise_square(duration: f64, edit: impl Fn(String) -> String) -> Scenario {
    let text = std::fs::read_to_string(scenarios().join("noise-square.toml"))
        .unwrap()
        .replace("duration = 30.0", &format!("duration = {duration}"));
    Scenario::parse(&edit(text), "noise.toml".as_ref()).unwrap()
}

/// `gv-square` (disk sensors) with `[noise]` of `kind`.
fn gv_square_noisy(kind: &str, duration: f64) -> Scenario {
    let text = std::fs::read_to_string(scenarios().join("gv-square.toml"))
        .unwrap()
        .replace("duration = 60.0", &format!("duration = {duration}"))
        + &format!("\n[noise]\nlocalisation = {{ kind = \"{kind}\", seed = 3 }}\n");
    Scenario::parse(&text, "gv-noise.toml".as_ref()).unwrap()
}

fn read(dir: &std::path::Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn a_noisy_run_is_the_same_bit_for_bit_for_a_seed_and_differs_for_another() {
    let scenario = noise_square(2.0, |t| t);
    let (a, b) = (scratch("noise-a"), scratch("noise-b"));
    let summary = run_to(&scenario, &a);
    run_to(&scenario, &b);
    for name in [
        "timeseries.csv",
        "trajectory.csv",
        "final.json",
        "final.toml",
    ] {
        assert_eq!(read(&a, name), read(&b, name), "{name}");
    }
    let series = read(&a, "timeseries.csv");
    assert!(
        series.starts_with("t,H,coverage,quality_ratio,true_coverage\n"),
        "{series}"
    );
    assert_eq!(series.lines().count(), 12);
    // summary.json reports both coverages; the guaranteed one is the planner's `coverage`.
    let json: Value = serde_json::from_str(&read(&a, "summary.json")).unwrap();
    assert_eq!(json["guaranteed_coverage"], json["coverage"]);
    let true_coverage = json["true_coverage"].as_f64().unwrap();
    assert_eq!(Some(true_coverage), summary.true_coverage);
    assert!(true_coverage > json["coverage"].as_f64().unwrap());
    // final.toml keeps the noise, so that it runs on as this run did.
    let back = Scenario::parse(&read(&a, "final.toml"), "final.toml".as_ref()).unwrap();
    assert_eq!(back.noise(), scenario.noise());

    let other = noise_square(2.0, |t| t.replace("seed = 7", "seed = 8"));
    let c = scratch("noise-c");
    run_to(&other, &c);
    assert_ne!(read(&a, "trajectory.csv"), read(&c, "trajectory.csv"));
}

#[test]
fn the_law_is_computed_at_the_estimate_and_moves_the_truth() {
    // No motion limits and no keep_in_region: the step is `truth + dt K v(estimate)` with the
    // state limits, exactly.
    let scenario = noise_square(1.0, |t| t);
    let mut sim = Simulation::new(&scenario).unwrap();
    let region = scenario.region();
    let tol = Tolerance::for_extent(region.extent());
    let law = law_by_name("gradient").unwrap();
    let spec = scenario.control().unwrap();
    for _ in 0..3 {
        let (truth, estimate) = (sim.swarm().clone(), sim.estimate().clone());
        assert_ne!(truth, estimate);
        let v = law
            .velocities(region, scenario.density(), &estimate, &tol)
            .unwrap();
        let flat: Vec<f64> = match &v {
            Velocities::Ptz(v) => v.iter().flat_map(PtzGradient::to_array).collect(),
            Velocities::Disk(v) => v.iter().flat_map(|c| [c.x, c.y]).collect(),
        };
        assert_eq!(flat, sim.law_direction());
        let expected = advance_limited(
            &truth,
            &v,
            &spec.stepper_gains(region, scenario.density()).unwrap(),
            spec.dt_s(),
            &spec.limits(),
        );
        sim.step().unwrap();
        assert_eq!(sim.swarm(), &expected);
    }
}

#[test]
fn every_estimate_is_in_its_uncertainty_set_and_the_true_coverage_is_at_least_the_guaranteed() {
    let ptz = |kind: &str| {
        noise_square(6.0, |t| {
            t.replace(
                "kind = \"uniform\", seed = 7",
                &format!("kind = \"{kind}\", seed = 11"),
            )
        })
    };
    for scenario in [
        ptz("uniform"),
        ptz("gaussian"),
        gv_square_noisy("uniform", 3.0),
        gv_square_noisy("gaussian", 3.0),
    ] {
        let mut sim = Simulation::new(&scenario).unwrap();
        let steps = sim.steps_planned();
        let mut margin = f64::INFINITY;
        for step in 0..=steps {
            assert!(
                within_uncertainty(sim.swarm(), sim.estimate(), 1e-12),
                "{}: step {step}",
                scenario.name()
            );
            let guaranteed = sim.evaluation().coverage;
            let truth = sim.true_coverage().unwrap();
            // The guarantee, up to the flattening of the footprints' boundaries (chords of at
            // most 1e-5 of the extent: well below 1e-6 of the region's measure).
            assert!(
                truth >= guaranteed - 1e-6,
                "{}: step {step}: true {truth} < guaranteed {guaranteed}",
                scenario.name()
            );
            margin = margin.min(truth - guaranteed);
            if step < steps {
                sim.step().unwrap();
            }
        }
        // The noise is real: the truth and the estimate differ, and the guarantee is not tight.
        assert!(margin > 0.0, "{}: {margin}", scenario.name());
    }
}

/// The shipped noisy scenario's text with `[noise]` replaced by `table`.
fn with_noise_table(table: &str) -> String {
    std::fs::read_to_string(scenarios().join("noise-square.toml"))
        .unwrap()
        .replace(
            "[noise]                              # our choice of seed\nlocalisation = { kind = \"uniform\", seed = 7 }\n",
            table,
        )
}

#[test]
fn invalid_noise_and_communication_tables_name_the_field() {
    let noise = |t: &str| with_noise_table(&format!("[noise]\n{t}\n"));
    assert_names(
        &noise("localisation = { kind = \"laplace\", seed = 7 }"),
        &[
            "noise.localisation.kind",
            "\"laplace\"",
            "\"uniform\" or \"gaussian\"",
        ],
    );
    assert_names(
        &noise("localisation = { seed = 7 }"),
        &["noise.localisation.kind", "required"],
    );
    assert_names(
        &noise("localisation = { kind = \"uniform\", seed = -1 }"),
        &["noise.localisation.seed", "-1", "non-negative integer"],
    );
    assert_names(
        &noise("localisation = { kind = \"uniform\", sigma = 0.1 }"),
        &["sigma", "unknown field"],
    );
    assert_names(&noise("jitter = 1"), &["noise.jitter", "unknown field"]);
    assert_names(&noise(""), &["noise.localisation", "required"]);
    let comm = |t: &str| with_noise_table(&format!("[communication]\n{t}\n"));
    for bad in ["-1.0", "nan", "inf", "-inf"] {
        assert_names(
            &comm(&format!("range_m = {bad}")),
            &[
                "communication.range_m",
                "finite number of metres, at least 0",
            ],
        );
    }
    assert_names(&comm(""), &["communication.range_m", "required"]);
    assert_names(
        &comm("range_m = 1.0\nhops = 2"),
        &["communication.hops", "unknown field"],
    );
    // Both apply to runs only; noise not to flown runs.
    let no_control = |table: &str| {
        let t = with_noise_table(table);
        let start = t.find("[control]").unwrap();
        let end = t.find("zoom = 0.0005\n").unwrap() + "zoom = 0.0005\n".len();
        format!("{}{}", &t[..start], &t[end..])
    };
    assert_names(
        &no_control("[noise]\nlocalisation = { kind = \"uniform\" }\n"),
        &["noise", "add a [control] table"],
    );
    assert_names(
        &no_control("[communication]\nrange_m = 1.0\n"),
        &["communication", "add a [control] table"],
    );
    assert_names(
        &with_noise_table("[noise]\nlocalisation = { kind = \"uniform\" }\n[vehicle]\n"),
        &["noise", "flown runs"],
    );
    // A seed is optional (0), an integer range is a number of metres.
    let ok = Scenario::parse(
        &with_noise_table(
            "[noise]\nlocalisation = { kind = \"gaussian\" }\n[communication]\nrange_m = 2\n",
        ),
        "s.toml".as_ref(),
    )
    .unwrap();
    assert_eq!(ok.noise().map(|n| n.seed), Some(0));
    assert_eq!(ok.communication().map(|c| c.range_m), Some(2.0));
}
