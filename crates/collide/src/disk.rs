//! A horizontal uncertainty disk and the signed gap between two of them.

use gvcover_geometry::Coord;
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Ball;

/// The disk of radius `radius_m` around an agent's nominal ground position: every position the
/// agent may truly be at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disk {
    /// The nominal ground position, metres.
    pub centre: Coord<f64>,
    /// The horizontal uncertainty `r^q` (or `r^u`), metres; non-negative.
    pub radius_m: f64,
}

impl Disk {
    /// The disk of radius `radius_m` around `[x, y]`.
    pub fn new(centre: [f64; 2], radius_m: f64) -> Self {
        Self {
            centre: Coord {
                x: centre[0],
                y: centre[1],
            },
            radius_m,
        }
    }
}

/// The signed gap between two disks: the distance between them when they are apart, minus the
/// depth of their overlap when they overlap (`|c_a − c_b| − r_a − r_b`), from parry's ball–ball
/// contact.
///
/// ```
/// use gvcover_collide::{Disk, disk_gap};
/// let gap = disk_gap(&Disk::new([0.0, 0.0], 1.0), &Disk::new([3.0, 4.0], 0.5));
/// assert!((gap - 3.5).abs() < 1e-12);
/// let overlap = disk_gap(&Disk::new([0.0, 0.0], 1.0), &Disk::new([1.0, 0.0], 0.5));
/// assert!((overlap + 0.5).abs() < 1e-12);
/// ```
pub fn disk_gap(a: &Disk, b: &Disk) -> f64 {
    let pa = Pose::translation(a.centre.x, a.centre.y);
    let pb = Pose::translation(b.centre.x, b.centre.y);
    // parry asserts nothing on ball radii; non-finite input gives a non-finite gap.
    let contact = query::contact(
        &pa,
        &Ball::new(a.radius_m),
        &pb,
        &Ball::new(b.radius_m),
        f64::INFINITY,
    );
    match contact {
        Ok(Some(c)) => c.dist,
        // Unreachable for two balls; the closed form keeps the function total.
        _ => {
            let d = Vector::new(b.centre.x - a.centre.x, b.centre.y - a.centre.y);
            d.length() - a.radius_m - b.radius_m
        }
    }
}
