//! One PTZ control step's work for `N` random agents (default 300; the `ptz_step` benchmark's
//! workload, [`random_ptz_swarm`] with seed 42): the evaluation (footprints, quality partition,
//! neutral zone) and the gradient from it, which is what `Stepper::step` computes. For profilers:
//! `RAYON_NUM_THREADS=1 valgrind --tool=callgrind target/release/examples/profile_ptz 300`, whose
//! instruction count is steadier than wall time on a shared machine. With a second argument
//! `eval` only the evaluation runs; with `step`, a stepper is built as the `ptz_step` benchmark
//! builds it (its evaluation and gradient) and takes one step, which reuses what the first
//! evaluation left ([`gvcover_partition::reuse`]). The step's own count is the difference with
//! the run without `step` (the same swarm, evaluation and gradient); callgrind's
//! `--toggle-collect` would miss it, the work running on rayon's worker thread.

use gvcover_benches::random_ptz_swarm;
use gvcover_control::{
    Gains, Stepper, StepperConfig, Swarm, evaluate_swarm, law_by_name, ptz_gradient_with,
};
use gvcover_geometry::{Density, Tolerance};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(300);
    let mode = std::env::args().nth(2);
    let eval_only = mode.as_deref() == Some("eval");
    let (region, camera, agents) = random_ptz_swarm(n, 42);
    let tol = Tolerance::for_extent(region.extent());
    let density = Density::Uniform;
    if mode.as_deref() == Some("step") {
        step(region, density, Swarm::Ptz { camera, agents }, tol);
        return;
    }
    let swarm = Swarm::Ptz {
        camera,
        agents: agents.clone(),
    };
    let e = match evaluate_swarm(&region, &density, &swarm, &tol) {
        Ok(e) => e,
        Err(err) => {
            eprintln!("{err}");
            std::process::exit(2);
        }
    };
    eprintln!(
        "{n} agents: H = {}, coverage {}, {} ties",
        e.h,
        e.coverage,
        e.ties.len()
    );
    if !eval_only {
        let g = ptz_gradient_with(&region, &density, &camera, &agents, &e, &tol);
        let norm: f64 = g.map_or(f64::NAN, |g| {
            g.iter()
                .flat_map(|v| v.to_array())
                .map(|c| c * c)
                .sum::<f64>()
                .sqrt()
        });
        eprintln!("gradient norm {norm}");
    }
}

/// One step of a stepper built as `benches/benches/control.rs` builds the `ptz_step` one.
fn step(region: gvcover_geometry::Region, density: Density, swarm: Swarm, tol: Tolerance) {
    let config = StepperConfig {
        dt_s: 0.2,
        gains: Gains {
            xy: 0.25,
            z: 0.25,
            pan: 0.0005,
            tilt: 0.0005,
            zoom: 0.0005,
        },
        monotone: false,
        max_halvings: 10,
    };
    let built = law_by_name("gradient")
        .ok_or_else(|| "no gradient law".to_string())
        .and_then(|law| {
            Stepper::new(region, density, swarm, law, config, tol).map_err(|e| e.to_string())
        });
    let mut stepper = match built {
        Ok(s) => s,
        Err(err) => {
            eprintln!("{err}");
            std::process::exit(2);
        }
    };
    match stepper.step() {
        Ok(report) => eprintln!(
            "one step: H = {}, reuse (rebuilds, reuses) = {:?}",
            report.h,
            stepper.reuse_counts()
        ),
        Err(err) => {
            eprintln!("{err}");
            std::process::exit(2);
        }
    }
}
