//! Shared fixtures and finite-difference helpers.

use gvcover_control::{Gains, Stepper, StepperConfig, Swarm, law_by_name};
use gvcover_geometry::{Coord, Density, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, PtzAgent, evaluate_disk, evaluate_ptz};
use gvcover_sensing::{
    DiskAgent, ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, Uncertainty,
};

pub fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

pub fn square(side: f64) -> Region {
    Region::new(
        vec![c(0.0, 0.0), c(side, 0.0), c(side, side), c(0.0, side)],
        vec![],
    )
    .unwrap()
}

/// The concave region of the paper's case 3.
pub fn concave() -> Region {
    Region::new(
        vec![
            c(0.0, 0.0),
            c(0.0, 5.0),
            c(5.0, 5.0),
            c(5.0, 3.5),
            c(2.5, 3.5),
            c(2.5, 1.5),
            c(5.0, 1.5),
            c(5.0, 0.0),
        ],
        vec![],
    )
    .unwrap()
}

/// The camera of Section 5.2 with the given modelling choices.
pub fn camera(footprint: FootprintModel, erosion: ErosionMode) -> PtzCamera {
    PtzCamera {
        limits: PtzLimits {
            z_min_m: 0.3,
            z_max_m: 2.3,
            tilt_max_rad: 30f64.to_radians(),
            half_fov_min_rad: 15f64.to_radians(),
            half_fov_max_rad: 35f64.to_radians(),
        },
        footprint,
        erosion,
    }
}

pub fn paper_camera() -> PtzCamera {
    camera(FootprintModel::Paper, ErosionMode::Paper)
}

pub fn ptz(x: f64, y: f64, z: f64, pan_deg: f64, tilt_deg: f64, fov_deg: f64) -> PtzAgent {
    PtzAgent {
        pose: PtzPose {
            q: c(x, y),
            z_m: z,
            pan_rad: pan_deg.to_radians(),
            tilt_rad: tilt_deg.to_radians(),
            half_fov_rad: fov_deg.to_radians(),
        },
        uncertainty: Uncertainty {
            horizontal_m: 0.05,
            vertical_m: 0.05,
        },
    }
}

/// The six agents of Table 2 at the Section 5.2 start.
pub fn table2() -> Vec<PtzAgent> {
    [0.6, 0.5, 1.0, 1.5, 2.0, 2.5]
        .iter()
        .map(|&x| ptz(x, 1.0, 0.5, 0.0, 0.0, 20.0))
        .collect()
}

pub fn disk(x: f64, y: f64, rs: f64, ru: f64) -> DiskAgent {
    DiskAgent {
        q: c(x, y),
        radius_m: rs,
        uncertainty_m: ru,
    }
}

/// A fine tolerance, so that the flattening error of `H` is far below the finite-difference error.
pub fn fine(region: &Region) -> Tolerance {
    Tolerance::for_extent(region.extent()).refined(1e-1)
}

/// Agent `i` with state component `k` (x, y, z, θ, h, δ) moved by `e`.
pub fn moved(agents: &[PtzAgent], i: usize, k: usize, e: f64) -> Vec<PtzAgent> {
    let mut a = agents.to_vec();
    let p = &mut a[i].pose;
    match k {
        0 => p.q.x += e,
        1 => p.q.y += e,
        2 => p.z_m += e,
        3 => p.pan_rad += e,
        4 => p.tilt_rad += e,
        _ => p.half_fov_rad += e,
    }
    a
}

/// Central difference of `H` in component `k` of agent `i`.
#[allow(clippy::too_many_arguments)]
pub fn ptz_fd(
    region: &Region,
    density: &Density,
    cam: &PtzCamera,
    agents: &[PtzAgent],
    i: usize,
    k: usize,
    e: f64,
    tol: &Tolerance,
) -> f64 {
    let h = |s: f64| {
        evaluate_ptz(region, density, cam, &moved(agents, i, k, s), tol)
            .unwrap()
            .h
    };
    (h(e) - h(-e)) / (2.0 * e)
}

/// Central differences of `H` in `x` and `y` of disk agent `i`.
pub fn disk_fd(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    i: usize,
    e: f64,
    tol: &Tolerance,
) -> Coord<f64> {
    let h = |dx: f64, dy: f64| {
        let mut a = agents.to_vec();
        a[i].q.x += dx;
        a[i].q.y += dy;
        evaluate_disk(region, density, &a, kind, tol).unwrap().h
    };
    c(
        (h(e, 0.0) - h(-e, 0.0)) / (2.0 * e),
        (h(0.0, e) - h(0.0, -e)) / (2.0 * e),
    )
}

/// A gradient-law stepper of PTZ cameras (the paper's camera), `dt = 0.2 s`, at most 10 halvings.
pub fn gradient_ptz_stepper(
    region: Region,
    density: Density,
    agents: Vec<PtzAgent>,
    gains: Gains,
    monotone: bool,
) -> Stepper {
    let tol = Tolerance::for_extent(region.extent());
    let swarm = Swarm::Ptz {
        camera: paper_camera(),
        agents,
    };
    let config = StepperConfig {
        dt_s: 0.2,
        gains,
        monotone,
        max_halvings: 10,
    };
    Stepper::new(
        region,
        density,
        swarm,
        law_by_name("gradient").unwrap(),
        config,
        tol,
    )
    .unwrap()
}

/// The gains of Section 5.2.
pub fn paper_gains() -> Gains {
    Gains {
        xy: 0.25,
        z: 0.25,
        pan: 0.0005,
        tilt: 0.0005,
        zoom: 0.0005,
    }
}
