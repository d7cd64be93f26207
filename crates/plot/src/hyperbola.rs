//! The hyperbolic boundary of a GV pair as the distance and the uncertainty radii change (the
//! paper's Fig. 3).

use std::path::Path;

use gvcover_geometry::{
    Coord, CurveId, CurvedPolygon, HyperbolicHalfPlane, Tolerance, clip_convex,
};
use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::{Circle, PathElement, Text};
use plotters::style::Color;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::clip::{Pt, Window, dashes};
use crate::fill::{FillBackend, RingFill};
use crate::output::{DrawError, Figure, save};
use crate::palette::{self, CELL_EDGE, INK};
use crate::partition::{circle, decimate, stroke};
use crate::{PlotError, Style, font};

/// A grid of small panels, one per case `(d_ij, r_i + r_j)`: the foci `q_i = (−d/2, 0)` and
/// `q_j = (d/2, 0)` with their uncertainty disks (each of radius `(r_i + r_j)/2`), the guaranteed
/// regions `H_ij^g` and `H_ji^g` shaded in the two agents' colours and bounded by their hyperbola
/// branches (from [`HyperbolicHalfPlane`], flattened by exact clipping), and the ordinary Voronoi
/// bisector dashed. Each panel is captioned `d = …, r_i + r_j = …`; when `d ≤ r_i + r_j` the
/// disks overlap, both regions are empty, and the panel says so.
///
/// The grid has `ceil(sqrt(n))` columns. The format follows the extension: `.svg` or `.png`.
pub fn hyperbola_panels(path: &Path, cases: &[(f64, f64)], style: &Style) -> Result<(), PlotError> {
    save(path, style, &Panels(cases))
}

struct Panels<'a>(&'a [(f64, f64)]);

impl Figure for Panels<'_> {
    fn draw<DB: FillBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&palette::BACKGROUND)?;
        let n = self.0.len();
        if n == 0 {
            let (w, h) = root.dim_in_pixel();
            let at = (
                i32::try_from(w / 2).unwrap_or(0),
                i32::try_from(h / 2).unwrap_or(0),
            );
            let style = font::text(16.0).pos(Pos::new(HPos::Center, VPos::Center));
            root.draw(&Text::new("no cases", at, style))?;
            return Ok(());
        }
        let cols = (n as f64).sqrt().ceil().max(1.0) as usize;
        let rows = n.div_ceil(cols);
        let areas = root.split_evenly((rows, cols));
        for (&(d, rsum), area) in self.0.iter().zip(areas.iter()) {
            draw_case(area, d, rsum)?;
        }
        Ok(())
    }
}

fn draw_case<DB: FillBackend>(
    area: &DrawingArea<DB, Shift>,
    d: f64,
    rsum: f64,
) -> Result<(), DrawError> {
    let finite = d.is_finite() && rsum.is_finite();
    let (d, rsum) = if finite {
        (d.max(0.0), rsum.max(0.0))
    } else {
        (0.0, 0.0)
    };
    let caption = if finite {
        format!("d = {d:.2}, r_i + r_j = {rsum:.2}")
    } else {
        "d, r_i + r_j not finite".to_owned()
    };
    let half = d.max(rsum).max(1e-6);
    let (w, h) = area.dim_in_pixel();
    let aspect = f64::from(w.saturating_sub(40).max(1)) / f64::from(h.saturating_sub(50).max(1));
    let view = Window {
        x0: -half,
        x1: half,
        y0: -half,
        y1: half,
    }
    .with_aspect(aspect);
    let mut chart = ChartBuilder::on(area)
        .margin(6)
        .caption(caption, font::text(14.0))
        .x_label_area_size(22)
        .y_label_area_size(34)
        .build_cartesian_2d(view.x0..view.x1, view.y0..view.y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(5)
        .y_labels(5)
        .label_style(font::text(10.0))
        .draw()?;
    let plot = chart.plotting_area();
    let m_per_px = view.width() / f64::from(plot.dim_in_pixel().0.max(1));

    let (qi, qj) = (
        Coord {
            x: -0.5 * d,
            y: 0.0,
        },
        Coord { x: 0.5 * d, y: 0.0 },
    );
    let r = 0.5 * rsum;
    let tol = Tolerance::for_extent(view.width().hypot(view.height())).refined(100.0);
    let rect = CurvedPolygon::rectangle(
        Coord {
            x: view.x0,
            y: view.y0,
        },
        Coord {
            x: view.x1,
            y: view.y1,
        },
    );
    const BRANCH: CurveId = CurveId(1);
    let mut empty = true;
    for (k, (a, b)) in [(qi, qj), (qj, qi)].into_iter().enumerate() {
        let h = HyperbolicHalfPlane::new(a, r, b, r);
        let region = clip_convex(&rect, &h, BRANCH, &tol);
        if region.is_empty() {
            continue;
        }
        empty = false;
        let ring: Vec<Pt> = region.points.iter().map(|p| (p.x, p.y)).collect();
        plot.draw(&RingFill::new([ring], palette::agent_fill(k)))?;
        for branch in curve_chains(&region, BRANCH) {
            plot.draw(&PathElement::new(branch, stroke(palette::agent(k), 2)))?;
        }
    }
    // The Voronoi bisector, for reference.
    for dash in dashes(
        &[(0.0, view.y0), (0.0, view.y1)],
        5.0 * m_per_px,
        4.0 * m_per_px,
    ) {
        plot.draw(&PathElement::new(dash, stroke(CELL_EDGE, 1)))?;
    }
    for (k, q) in [qi, qj].into_iter().enumerate() {
        let c = (q.x, q.y);
        if r > 0.0 {
            plot.draw(&PathElement::new(
                decimate(circle(c, r), 2.0 * m_per_px),
                stroke(palette::agent(k), 1),
            ))?;
        }
        plot.draw(&Circle::new(c, 3, INK.filled()))?;
    }
    if empty {
        let style = font::text(12.0).pos(Pos::new(HPos::Center, VPos::Center));
        plot.draw(&Text::new(
            "disks overlap: no GV boundary",
            (0.0, view.y0 + 0.15 * view.height()),
            style,
        ))?;
    }
    Ok(())
}

/// The chains of consecutive edges of `poly` that approximate curve `id`, as polylines.
fn curve_chains(poly: &CurvedPolygon, id: CurveId) -> Vec<Vec<Pt>> {
    let n = poly.points.len().min(poly.edges.len());
    let on = |k: usize| poly.edges[k % n].curve == id;
    let mut out = Vec::new();
    if n == 0 {
        return out;
    }
    let Some(start) = (0..n).find(|&k| !on(k)) else {
        // Every edge is on the curve: the closed ring.
        let mut ring: Vec<Pt> = poly.points.iter().map(|p| (p.x, p.y)).collect();
        ring.push(ring[0]);
        return vec![ring];
    };
    let mut current: Vec<Pt> = Vec::new();
    for step in 1..=n {
        let k = (start + step) % n;
        if on(k) {
            if current.is_empty() {
                let p = poly.points[k];
                current.push((p.x, p.y));
            }
            let q = poly.points[(k + 1) % n];
            current.push((q.x, q.y));
        } else if current.len() >= 2 {
            out.push(std::mem::take(&mut current));
        } else {
            current.clear();
        }
    }
    if current.len() >= 2 {
        out.push(current);
    }
    out
}
