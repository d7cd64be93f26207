//! An oblique 3-D view of a swarm over its region (the paper's Figs. 10, 12, 14, right halves).

use std::path::Path;

use gvcover_control::Swarm;
use gvcover_geometry::Region;
use gvcover_partition::Evaluation;
use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::{EmptyElement, PathElement, Polygon, Text};
use plotters::style::Color;

use crate::clip::{Pt, clean_ring, clip_polyline, clip_ring, dashes};
use crate::fill::{FillBackend, RingFill};
use crate::output::{DrawError, Figure, save};
use crate::palette::{self, INK, NEUTRAL};
use crate::partition::{
    closed, closed_outline, decimate, marker_outline, marks, rings_of, stroke, window,
};
use crate::{PlotError, Style, font};

/// The region on the ground plane (white, holes grey), each agent's cell in its light colour and
/// its guaranteed footprint outlined, and each agent drawn at its altitude above its ground
/// position, with a dashed vertical line down to the ground and thin view-cone edges down to its
/// nominal footprint. The projection is a fixed oblique one; the vertical axis is the altitude
/// (zero for disk sensors). The format follows the extension: `.svg` or `.png`.
pub fn view_3d(
    path: &Path,
    title: &str,
    region: &Region,
    swarm: &Swarm,
    evaluation: &Evaluation,
    style: &Style,
) -> Result<(), PlotError> {
    let view = View3d {
        title,
        region,
        swarm,
        evaluation,
    };
    save(path, style, &view)
}

struct View3d<'a> {
    title: &'a str,
    region: &'a Region,
    swarm: &'a Swarm,
    evaluation: &'a Evaluation,
}

/// A ground point in plotters' 3-D coordinates, whose second axis is the vertical.
fn ground(p: Pt) -> (f64, f64, f64) {
    (p.0, 0.0, p.1)
}

impl Figure for View3d<'_> {
    fn draw<DB: FillBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&palette::BACKGROUND)?;
        let agents = marks(self.swarm);
        let w = window(self.region, agents.iter().map(|m| m.q)).with_aspect(1.0);
        let top = agents
            .iter()
            .map(|m| m.z_m)
            .filter(|z| z.is_finite())
            .fold(0.0_f64, f64::max);
        let top = if top > 0.0 { 1.15 * top } else { 1.0 };

        let mut builder = ChartBuilder::on(root);
        builder.margin(20);
        if !self.title.is_empty() {
            builder.caption(self.title, font::text(20.0));
        }
        let mut chart = builder.build_cartesian_3d(w.x0..w.x1, 0.0..top, w.y0..w.y1)?;
        chart.with_projection(|mut p| {
            p.yaw = 0.6;
            p.pitch = 0.45;
            p.scale = 0.8;
            p.into_matrix()
        });
        let metres = |v: &f64| format!("{v:.1} m");
        chart
            .configure_axes()
            .label_style(font::text(12.0))
            .x_formatter(&metres)
            .y_formatter(&metres)
            .z_formatter(&metres)
            .max_light_lines(2)
            .light_grid_style(INK.mix(0.05))
            .bold_grid_style(INK.mix(0.12))
            .axis_panel_style(palette::OUTSIDE.mix(0.35))
            .draw()?;

        let on_ground = |rings: Vec<Vec<Pt>>| -> Vec<Vec<(f64, f64, f64)>> {
            rings
                .into_iter()
                .map(|r| r.into_iter().map(ground).collect())
                .collect()
        };
        // Ground rings lose points closer than about two pixels, so that whole-pixel rounding
        // of the projection does not make them ragged.
        let (px_w, _) = root.dim_in_pixel();
        let step = 2.5 * w.width() / f64::from(px_w.max(1));
        let region_rings = rings_of(self.region.multi_polygon(), &w);
        chart.draw_series([RingFill::new(on_ground(region_rings.clone()), NEUTRAL)])?;
        for (i, report) in self.evaluation.agents.iter().enumerate() {
            let fill = RingFill::new(
                on_ground(rings_of(&report.cell, &w)),
                palette::agent_fill(i),
            );
            if !fill.is_empty() {
                chart.draw_series([fill])?;
            }
        }
        for ring in &region_rings {
            let mut r: Vec<_> = ring.iter().copied().map(ground).collect();
            r.push(ground(ring[0]));
            chart.draw_series([PathElement::new(r, stroke(INK, 2))])?;
        }
        for (i, report) in self.evaluation.agents.iter().enumerate() {
            let ring = report.guaranteed_footprint.ring(&self.evaluation.tolerance);
            for piece in clip_polyline(&closed(&ring), &w) {
                let pts: Vec<_> = decimate(piece, step).into_iter().map(ground).collect();
                chart.draw_series([PathElement::new(pts, stroke(palette::agent(i), 2))])?;
            }
        }
        let label = font::text(14.0);
        for (i, m) in agents.iter().enumerate() {
            if !(w.contains(m.q) && m.z_m.is_finite()) {
                continue;
            }
            let colour = palette::agent(i);
            let apex = (m.q.0, m.z_m.clamp(0.0, top), m.q.1);
            // The view cone: edges from the camera to four points of its nominal footprint.
            let footprint = self
                .evaluation
                .agents
                .get(i)
                .map(|r| {
                    let ring = r.footprint.ring(&self.evaluation.tolerance);
                    clean_ring(ring.iter().map(|c| (c.x, c.y)))
                })
                .unwrap_or_default();
            let n = footprint.len();
            if n >= 4 && m.z_m > 0.0 {
                for k in 0..4 {
                    let p = footprint[k * n / 4];
                    if w.contains(p) {
                        let edge = vec![apex, ground(p)];
                        chart.draw_series([PathElement::new(
                            edge,
                            stroke(palette::tint(colour, 0.6), 1),
                        )])?;
                    }
                }
                let ring = clip_ring(&footprint, &w);
                if !ring.is_empty() {
                    let mut r: Vec<_> = decimate(ring.iter().copied(), step)
                        .into_iter()
                        .map(ground)
                        .collect();
                    r.push(ground(ring[0]));
                    chart.draw_series([PathElement::new(r, stroke(colour, 1))])?;
                }
            }
            if m.z_m > 0.0 {
                // A dashed plumb line, dashed in the vertical coordinate.
                let steps = dashes(&[(0.0, 0.0), (0.0, m.z_m)], m.z_m / 15.0, m.z_m / 30.0);
                for dash in steps {
                    let pts: Vec<_> = dash.iter().map(|&(_, z)| (m.q.0, z, m.q.1)).collect();
                    chart.draw_series([PathElement::new(pts, stroke(colour, 1))])?;
                }
            }
            chart.draw_series([EmptyElement::at(apex)
                + Polygon::new(marker_outline(i), colour.filled())
                + PathElement::new(closed_outline(i), stroke(INK, 1))
                + Text::new(i.to_string(), (7, -18), label.clone())])?;
        }
        Ok(())
    }
}
