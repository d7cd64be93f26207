//! Take-off (issue 16): `launch = [x, y]` or `launch_lonlat = [lon, lat]` places every agent on
//! a square grid centred on the launch point, before the agents are validated.
//!
//! The grid has `k = ⌈√n⌉` columns and `⌈n / k⌉` rows, filled row by row from the south-west,
//! with a spacing `s = 2 r_max + margin` between neighbours' centres (`r_max` the largest
//! horizontal uncertainty of the agents): neighbours' uncertainty disks are at least `margin`
//! apart. The margin is `launch_margin_m`, by default `max(r_max, extent / 100)`, so that the
//! same scenario scaled by any factor gives the same grid scaled. A PTZ agent starts at its
//! `altitude_m`, by default `z_min + r^z`, the lowest altitude a simulation keeps.

use gvcover_geometry::{Coord, Region};
use gvcover_mission::LocalFrame;
use gvcover_sensing::Uncertainty;
use toml::Spanned;

use super::{Checker, Sensor, list_text, num_text};
use crate::format::{Num, NumList, RawAgent};

/// The raw launch fields.
pub(super) struct LaunchFields<'a> {
    pub(super) launch: Option<&'a NumList>,
    pub(super) launch_lonlat: Option<&'a NumList>,
    pub(super) margin: Option<&'a Num>,
    pub(super) agents_csv: bool,
}

/// Spacing on the launch grid: `2 r_max + margin`.
pub(crate) fn launch_spacing(r_max: f64, margin: f64) -> f64 {
    2.0 * r_max + margin
}

/// The default margin, `max(r_max, extent / 100)`.
pub(crate) fn default_margin(r_max: f64, extent: f64) -> f64 {
    r_max.max(0.01 * extent)
}

/// The grid offsets of `n` agents at spacing `s`, centred on the origin.
pub(crate) fn launch_grid(n: usize, s: f64) -> Vec<Coord<f64>> {
    let mut k = 1;
    while k * k < n {
        k += 1;
    }
    let rows = n.div_ceil(k.max(1));
    (0..n)
        .map(|a| {
            let (col, row) = ((a % k) as f64, (a / k) as f64);
            Coord {
                x: (col - 0.5 * (k as f64 - 1.0)) * s,
                y: (row - 0.5 * (rows as f64 - 1.0)) * s,
            }
        })
        .collect()
}

impl Checker<'_> {
    /// Places the agents at the launch point (module docs); reports why it cannot.
    pub(super) fn launch(
        &mut self,
        fields: &LaunchFields<'_>,
        agents: Option<&mut Spanned<Vec<Spanned<RawAgent>>>>,
        region: Option<&Region>,
        frame: Option<&LocalFrame>,
        sensor: Option<&Sensor>,
        base: Uncertainty,
    ) {
        let Some((path, list)) = (match (fields.launch, fields.launch_lonlat) {
            (Some(l), None) => Some(("launch", l)),
            (None, Some(l)) => Some(("launch_lonlat", l)),
            (Some(_), Some(l)) => {
                self.report(
                    "launch_lonlat",
                    Some(l.span()),
                    Some(list_text(l.get_ref())),
                    "give either launch (metres) or launch_lonlat, not both",
                );
                return;
            }
            (None, None) => {
                if let Some(m) = fields.margin {
                    self.report(
                        "launch_margin_m",
                        Some(m.span()),
                        None,
                        "applies only with a launch point (launch or launch_lonlat)",
                    );
                }
                for a in agents.iter().flat_map(|l| l.get_ref().iter()) {
                    if let Some(z) = &a.get_ref().altitude_m {
                        self.report(
                            "agents[].altitude_m",
                            Some(z.span()),
                            None,
                            "applies only with a launch point (launch or launch_lonlat); give position = [x, y, z]",
                        );
                    }
                }
                None
            }
        }) else {
            return;
        };
        if fields.agents_csv {
            self.report(
                path,
                Some(list.span()),
                None,
                "applies to [[agents]] tables, not to agents_csv (whose rows give the positions)",
            );
            return;
        }
        let point = if path == "launch" {
            self.list(path, list, &[2], "2 values [x, y] in metres", |c, p, n| {
                c.length(p, n)
            })
            .map(|v| Coord { x: v[0], y: v[1] })
        } else {
            match (self.lonlat(path, list, false), frame) {
                (Some(v), Some(f)) => Some(f.to_local(v[0], v[1])),
                (Some(_), None) => {
                    self.report(
                        path,
                        Some(list.span()),
                        Some(list_text(list.get_ref())),
                        "needs a geographic region: region.geojson, or region.origin_lonlat for a region in metres",
                    );
                    None
                }
                (None, _) => None,
            }
        };
        let margin = match fields.margin {
            Some(m) => self.non_negative_length("launch_margin_m", m).map(Some),
            None => Some(None),
        };
        let (Some(point), Some(margin), Some(region), Some(agents)) =
            (point, margin, region, agents)
        else {
            return;
        };
        if !region.contains(point) {
            self.report(
                path,
                Some(list.span()),
                Some(list_text(list.get_ref())),
                format!(
                    "the launch point ({}, {}) m lies outside the region or in a no-fly zone (a hole)",
                    num_text(point.x),
                    num_text(point.y)
                ),
            );
            return;
        }
        let entries = agents.get_mut();
        let radius = |a: &RawAgent| {
            a.uncertainty
                .as_ref()
                .and_then(|u| u.get_ref().horizontal.as_ref())
                .map_or(base.horizontal_m, |h| *h.get_ref())
        };
        let r_max = entries
            .iter()
            .map(|a| radius(a.get_ref()))
            .filter(|r| r.is_finite())
            .fold(0.0, f64::max);
        let margin = margin.unwrap_or_else(|| default_margin(r_max, region.extent()));
        let spacing = launch_spacing(r_max, margin);
        let offsets = launch_grid(entries.len(), spacing);
        for (i, (agent, offset)) in entries.iter_mut().zip(offsets).enumerate() {
            let span = agent.span();
            let raw = agent.get_mut();
            if let Some(p) = &raw.position {
                self.report(
                    format!("agents[{i}].position"),
                    Some(p.span()),
                    Some(list_text(p.get_ref())),
                    format!("with {path} every agent starts at the launch point: leave out position (give altitude_m for a PTZ agent's altitude)"),
                );
                continue;
            }
            let at = Coord {
                x: point.x + offset.x,
                y: point.y + offset.y,
            };
            if !region.contains(at) {
                self.report(
                    path,
                    Some(list.span()),
                    Some(list_text(list.get_ref())),
                    format!(
                        "agent {i}'s place on the launch grid (spacing {} m), ({}, {}) m, lies outside the region or in a no-fly zone: move the launch point away from the boundary",
                        num_text(spacing),
                        num_text(at.x),
                        num_text(at.y)
                    ),
                );
                continue;
            }
            let mut position = vec![
                Spanned::new(span.clone(), at.x),
                Spanned::new(span.clone(), at.y),
            ];
            match sensor {
                Some(Sensor::Ptz(camera, _)) => {
                    let z = raw.altitude_m.as_ref().map_or_else(
                        || {
                            let rz = raw
                                .uncertainty
                                .as_ref()
                                .and_then(|u| u.get_ref().vertical.as_ref())
                                .map_or(base.vertical_m, |v| *v.get_ref());
                            camera.limits.z_min_m + rz
                        },
                        |z| *z.get_ref(),
                    );
                    let zspan = raw.altitude_m.as_ref().map_or(span.clone(), Spanned::span);
                    position.push(Spanned::new(zspan, z));
                }
                Some(Sensor::Disk) => {
                    if let Some(z) = &raw.altitude_m {
                        self.report(
                            format!("agents[{i}].altitude_m"),
                            Some(z.span()),
                            None,
                            "applies only to ptz sensors (sensor.kind = \"ptz\")",
                        );
                    }
                }
                None => return,
            }
            raw.position = Some(Spanned::new(span, position));
        }
    }
}
