//! One pass for the evaluation and the gradient of disk swarms: `evaluate_disk_with_gradient`
//! takes each covered cell's gradient terms as the evaluation makes the cell, and the stepper
//! uses it with the gradient law. Both must give, bit for bit, the evaluation and the gradient of
//! the two separate calls, and a stepper the run of one that evaluates and then steers.

use gvcover_control::{
    ControlError, ControlLaw, GradientLaw, Localisation, Stepper, StepperConfig, Swarm, Velocities,
    disk_gradient, disk_gradient_with_cells, evaluate_disk_with_gradient, law_by_name,
};
use gvcover_geometry::{Density, Gaussian, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, Evaluation, Retain, evaluate_disk};
use gvcover_sensing::DiskAgent;
use proptest::prelude::*;

use crate::common::{c, disk, square};

/// 64–140 agents over a square of side `side` (the paper's 6 m, a 400 m field), some outside it,
/// some with an empty guaranteed disk (`r^s ≤ r^u`), with a kind of cells and a density.
fn swarm() -> impl Strategy<Value = (Region, Vec<DiskAgent>, DiskPartitionKind, bool)> {
    (
        prop_oneof![Just(6.0f64), Just(400.0f64)],
        proptest::collection::vec(
            (-0.05..1.05f64, -0.05..1.05f64, 0.0..0.16f64, 0.0..0.02f64),
            64..140,
        ),
        prop_oneof![
            Just(DiskPartitionKind::Gv),
            Just(DiskPartitionKind::Voronoi),
            Just(DiskPartitionKind::Awgv)
        ],
        any::<bool>(),
    )
        .prop_map(|(side, pts, kind, gaussian)| {
            let agents = pts
                .into_iter()
                .map(|(x, y, r, u)| disk(side * x, side * y, side * r, side * u))
                .collect();
            (square(side), agents, kind, gaussian)
        })
}

fn density(region: &Region, gaussian: bool) -> Density {
    if !gaussian {
        return Density::Uniform;
    }
    let s = region.extent();
    let v = (0.3 * s).powi(2);
    Density::Gaussian(
        Gaussian::new(c(0.4 * s, 0.55 * s), [[v, 0.1 * v], [0.1 * v, 0.6 * v]]).unwrap(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn one_pass_is_the_evaluation_and_the_gradient_bit_for_bit(
        (region, agents, kind, gaussian) in swarm(),
    ) {
        let tol = Tolerance::for_extent(region.extent());
        let density = density(&region, gaussian);
        let full = evaluate_disk(&region, &density, &agents, kind, &tol).unwrap();
        let gradient = disk_gradient_with_cells(&region, &density, &agents, kind, &full.covered_cells, &tol);
        // The gradient alone takes each covered cell's terms as it is made too.
        let alone = disk_gradient(&region, &density, &agents, kind, &tol).unwrap();
        prop_assert_eq!(format!("{alone:?}"), format!("{gradient:?}"));
        for retain in [Retain::ReportsOnly, Retain::ForGradient] {
            let (e, g) = evaluate_disk_with_gradient(&region, &density, &agents, kind, &tol, retain).unwrap();
            prop_assert_eq!(format!("{g:?}"), format!("{gradient:?}"));
            let expected = match retain {
                Retain::ReportsOnly => Evaluation { gv_cells: Vec::new(), covered_cells: Vec::new(), ..full.clone() },
                Retain::ForGradient => full.clone(),
            };
            prop_assert_eq!(format!("{e:?}"), format!("{expected:?}"));
        }
    }
}

/// The gradient law without its one pass: evaluates, then steers (the stepper's other path).
struct TwoPasses;

impl ControlLaw for TwoPasses {
    fn name(&self) -> &'static str {
        "gradient"
    }

    fn velocities(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        GradientLaw.velocities(region, density, swarm, tol)
    }

    fn velocities_evaluated(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        evaluation: &Evaluation,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        GradientLaw.velocities_evaluated(region, density, swarm, evaluation, tol)
    }
}

/// Estimates drawn uniformly in each agent's uncertainty disk, a pure function of the step.
struct Noise;

impl Localisation for Noise {
    fn estimate(&self, step: u64, truth: &Swarm) -> Swarm {
        let mut out = truth.clone();
        if let Swarm::Disk { agents, .. } = &mut out {
            for (k, a) in agents.iter_mut().enumerate() {
                let t = 0.7 * step as f64 + 1.3 * k as f64;
                let rho = 0.9 * a.uncertainty_m;
                a.q = c(a.q.x + rho * t.cos(), a.q.y + rho * t.sin());
            }
        }
        out
    }
}

fn run(law: Box<dyn ControlLaw>, side: f64, noisy: bool, steps: usize) -> Vec<String> {
    let region = square(side);
    let tol = Tolerance::for_extent(region.extent());
    let n = 6;
    let spacing = side / (n as f64 + 1.0);
    let agents: Vec<DiskAgent> = (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            let wobble = 0.1 * spacing * (k as f64 * 0.9).sin();
            disk(
                spacing * (1.0 + 0.5 * i) + wobble,
                spacing * (1.0 + 0.5 * j),
                0.6 * spacing,
                0.05 * spacing,
            )
        })
        .collect();
    let config = StepperConfig {
        dt_s: 0.2,
        gains: gvcover_control::Gains {
            xy: 0.5,
            ..Default::default()
        },
        monotone: false,
        max_halvings: 10,
    };
    let swarm = Swarm::disk(DiskPartitionKind::Gv, agents);
    let mut s = Stepper::new(region, Density::Uniform, swarm, law, config, tol).unwrap();
    if noisy {
        s = s.with_localisation(Box::new(Noise)).unwrap();
    }
    let mut trace = Vec::new();
    for _ in 0..steps {
        let report = s.step().unwrap();
        let e = s.evaluation();
        trace.push(format!(
            "{report:?} {:?} {:?} {:?}",
            s.swarm(),
            s.last_velocities(),
            (e.h, e.coverage, e.neutral_measure, &e.agents)
        ));
    }
    trace
}

#[test]
fn a_stepper_in_one_pass_runs_as_one_that_evaluates_then_steers() {
    for side in [6.0, 400.0] {
        for noisy in [false, true] {
            let one = run(law_by_name("gradient").unwrap(), side, noisy, 8);
            let two = run(Box::new(TwoPasses), side, noisy, 8);
            assert_eq!(one, two, "{side} m, noise {noisy}");
        }
    }
    // The stepper's evaluation in one pass keeps no covered cell.
    let region = square(6.0);
    let tol = Tolerance::for_extent(6.0);
    let swarm = Swarm::disk(
        DiskPartitionKind::Gv,
        vec![disk(1.0, 1.0, 0.5, 0.05), disk(2.0, 1.2, 0.5, 0.05)],
    );
    let s = Stepper::new(
        region,
        Density::Uniform,
        swarm,
        Box::new(GradientLaw),
        StepperConfig::default(),
        tol,
    )
    .unwrap();
    assert!(s.evaluation().covered_cells.is_empty());
    assert_eq!(s.evaluation().agents.len(), 2);
}
