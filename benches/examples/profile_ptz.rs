//! One PTZ control step's work for `N` random agents (default 300; the `ptz_step` benchmark's
//! workload, [`random_ptz_swarm`] with seed 42): the evaluation (footprints, quality partition,
//! neutral zone) and the gradient from it, which is what `Stepper::step` computes. For profilers:
//! `RAYON_NUM_THREADS=1 valgrind --tool=callgrind target/release/examples/profile_ptz 300`, whose
//! instruction count is steadier than wall time on a shared machine. With a second argument
//! `eval` only the evaluation runs.

use gvcover_benches::random_ptz_swarm;
use gvcover_control::{Swarm, evaluate_swarm, ptz_gradient_with};
use gvcover_geometry::{Density, Tolerance};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(300);
    let eval_only = std::env::args().nth(2).as_deref() == Some("eval");
    let (region, camera, agents) = random_ptz_swarm(n, 42);
    let tol = Tolerance::for_extent(region.extent());
    let density = Density::Uniform;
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
