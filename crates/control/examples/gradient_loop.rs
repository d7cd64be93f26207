//! A gradient loop written by hand, then the same swarm under the crate's stepper.
//!
//! Six PTZ cameras start on the two sides of the paper's 6 m square (Section 5.2's layout); each
//! iteration evaluates the swarm, takes `∂H/∂ξ` from that evaluation's partition, and moves every
//! camera by `dt K ∂H/∂ξ` within its limits ([`advance_ptz`]). `H` rises; the stepper, with the
//! same gains, gives the same states bit for bit.
//!
//! `cargo run -p gvcover-control --example gradient_loop`
#![allow(clippy::print_stdout, reason = "an example prints its numbers")]

use gvcover_control::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let region = Region::rect([0.0, 0.0], [6.0, 6.0])?;
    let tol = Tolerance::for_region(&region);
    let density = Density::Uniform;
    let camera = PtzCamera::new(PtzLimits::paper());
    let start: Vec<PtzAgent> = [
        [0.6, 1.0],
        [0.6, 3.0],
        [0.6, 5.0],
        [5.4, 1.0],
        [5.4, 3.0],
        [5.4, 5.0],
    ]
    .iter()
    .map(|&[x, y]| {
        PtzAgent::new(
            PtzPose::from_degrees([x, y, 0.5], 0.0, 0.0, 20.0),
            Uncertainty::new(0.05, 0.05),
        )
    })
    .collect();
    let gains = Gains {
        xy: 0.25,
        z: 0.25,
        pan: 5e-4,
        tilt: 5e-4,
        zoom: 5e-4,
    };
    let (dt_s, steps) = (0.2, 50);

    let mut agents = start.clone();
    let mut first_h = None;
    for k in 0..=steps {
        let ev = evaluate_ptz(&region, &density, &camera, &agents, &tol)?;
        first_h.get_or_insert(ev.h);
        if k % 10 == 0 {
            println!(
                "t = {:>4.1} s  H = {:.6}  coverage {:.2} %",
                k as f64 * dt_s,
                ev.h,
                100.0 * ev.coverage
            );
        }
        if k == steps {
            break;
        }
        let grad = ptz_gradient_with(&region, &density, &camera, &agents, &ev, &tol)?;
        agents = advance_ptz(&camera, &agents, &grad, &gains, dt_s);
    }
    let h_loop = evaluate_ptz(&region, &density, &camera, &agents, &tol)?.h;
    assert!(
        h_loop > first_h.unwrap_or(f64::INFINITY),
        "gradient ascent raises H"
    );

    // The stepper does the same with the paper's law (and offers the monotone mode).
    let config = StepperConfig {
        dt_s,
        gains,
        ..StepperConfig::default()
    };
    let mut stepper = Stepper::new(
        region,
        density,
        Swarm::ptz(camera, start),
        Box::new(GradientLaw),
        config,
        tol,
    )?;
    for _ in 0..steps {
        stepper.step()?;
    }
    let same = stepper.swarm().ptz_agents() == Some(agents.as_slice());
    println!(
        "stepper after {steps} steps: H = {:.6}, same states as the loop: {same}",
        stepper.evaluation().h
    );
    assert!(same);
    Ok(())
}
