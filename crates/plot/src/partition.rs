//! Partition pictures (the paper's Figs. 2, 5-9): the region, every agent's cell, footprints,
//! uncertainty disk, marker and path, tie regions hatched, the neutral zone left white.

use std::path::Path;

use gvcover_control::Swarm;
use gvcover_geometry::{Coord, MultiPolygon, Region};
use gvcover_partition::Evaluation;
use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::{EmptyElement, PathElement, Polygon, Text};
use plotters::style::{Color, RGBColor, ShapeStyle};

use crate::clip::{Pt, Window, clean_ring, clip_polyline, clip_ring, dashes, hatch};
use crate::fill::{FillBackend, RingFill};
use crate::output::{DrawError, Figure, save};
use crate::palette::{self, CELL_EDGE, INK, NEUTRAL, OUTSIDE, TIE_FILL};
use crate::{PlotError, Style, font};

/// Draws one partition picture: the region outline (holes too); each agent's cell filled in a
/// light tint of the agent's colour; its guaranteed footprint outlined solid and its nominal
/// footprint dashed in the agent's colour; its uncertainty disk around the ground position; a
/// marker labelled with the agent's index (from 0, as in the runner's reports); tie regions
/// hatched in the tied agents' colours; and, when `paths` is given, the path of agent `i` as the
/// polyline `paths[i]`. The neutral zone stays white, the outside of the region (holes included)
/// is grey. Axes are in metres, with equal scales.
///
/// The format follows the extension of `path`: `.svg` or `.png`. Empty cells, empty guaranteed
/// footprints, agents outside the region and degenerate rings are drawn as far as they exist; a
/// swarm and an evaluation of different lengths are drawn up to the shorter.
///
/// ```no_run
/// # fn f(region: &gvcover_geometry::Region, swarm: &gvcover_control::Swarm,
/// #      evaluation: &gvcover_partition::Evaluation) -> Result<(), gvcover_plot::PlotError> {
/// use std::path::Path;
/// gvcover_plot::partition_figure(Path::new("final.svg"), "t = 20 s", region, swarm,
///     evaluation, None, &gvcover_plot::Style::default())?;
/// # Ok(()) }
/// ```
pub fn partition_figure(
    path: &Path,
    title: &str,
    region: &Region,
    swarm: &Swarm,
    evaluation: &Evaluation,
    paths: Option<&[Vec<Coord<f64>>]>,
    style: &Style,
) -> Result<(), PlotError> {
    let scene = Scene::new(title, region, swarm, evaluation, paths);
    save(path, style, &scene)
}

/// Two partition pictures side by side, each with its own title and axes (Fig. 2: Voronoi and GV;
/// or an initial and a final state). Each panel is drawn as by [`partition_figure`], without
/// paths.
pub fn partition_pair(
    path: &Path,
    titles: [&str; 2],
    panels: [(&Region, &Swarm, &Evaluation); 2],
    style: &Style,
) -> Result<(), PlotError> {
    let [(r0, s0, e0), (r1, s1, e1)] = panels;
    let pair = Pair([
        Scene::new(titles[0], r0, s0, e0, None),
        Scene::new(titles[1], r1, s1, e1, None),
    ]);
    save(path, style, &pair)
}

struct Pair<'a>([Scene<'a>; 2]);

impl Figure for Pair<'_> {
    fn draw<DB: FillBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&palette::BACKGROUND)?;
        let (w, _) = root.dim_in_pixel();
        let (left, right) = root.split_horizontally(w / 2);
        self.0[0].draw_panel(&left)?;
        self.0[1].draw_panel(&right)?;
        Ok(())
    }
}

/// What one agent looks like from above: ground position, uncertainty radius, altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Mark {
    /// Ground position, metres.
    pub(crate) q: Pt,
    /// Horizontal uncertainty radius, metres.
    pub(crate) radius_m: f64,
    /// Altitude, metres (zero for disk sensors).
    pub(crate) z_m: f64,
}

/// The marks of a swarm's agents, in order.
pub(crate) fn marks(swarm: &Swarm) -> Vec<Mark> {
    match swarm {
        Swarm::Ptz { agents, .. } => agents
            .iter()
            .map(|a| Mark {
                q: (a.pose.q.x, a.pose.q.y),
                radius_m: a.uncertainty.horizontal_m,
                z_m: a.pose.z_m,
            })
            .collect(),
        Swarm::Disk { agents, .. } => agents
            .iter()
            .map(|a| Mark {
                q: (a.q.x, a.q.y),
                radius_m: a.uncertainty_m,
                z_m: 0.0,
            })
            .collect(),
    }
}

/// The outline of agent `i`'s marker ([`palette::marker`]), in pixels around its position
/// (about 5 px across its half-width; the circle as a 16-gon).
pub(crate) fn marker_outline(i: usize) -> Vec<(i32, i32)> {
    use palette::Marker;
    match palette::marker(i) {
        Marker::Circle => (0..16)
            .map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / 16.0;
                (
                    (5.0 * a.cos()).round() as i32,
                    (5.0 * a.sin()).round() as i32,
                )
            })
            .collect(),
        Marker::Square => vec![(-4, -4), (4, -4), (4, 4), (-4, 4)],
        Marker::Triangle => vec![(0, -6), (5, 4), (-5, 4)],
        Marker::Diamond => vec![(0, -6), (5, 0), (0, 6), (-5, 0)],
        Marker::Cross => vec![
            (-2, -5),
            (2, -5),
            (2, -2),
            (5, -2),
            (5, 2),
            (2, 2),
            (2, 5),
            (-2, 5),
            (-2, 2),
            (-5, 2),
            (-5, -2),
            (-2, -2),
        ],
    }
}

/// [`marker_outline`] closed, for its stroke.
pub(crate) fn closed_outline(i: usize) -> Vec<(i32, i32)> {
    let mut v = marker_outline(i);
    if let Some(&p) = v.first() {
        v.push(p);
    }
    v
}

/// The window a picture of `region` shows: the region, and the points of `extra` (agents, paths)
/// that are not absurdly far from it, with a small margin.
pub(crate) fn window(region: &Region, extra: impl IntoIterator<Item = Pt>) -> Window {
    let (min, max) = region.bounds();
    let base = Window {
        x0: min.x,
        x1: max.x,
        y0: min.y,
        y1: max.y,
    };
    let extent = region.extent();
    let far = base.padded(extent);
    let mut w = base;
    for p in extra {
        if far.contains(p) {
            w = w.union(Window {
                x0: p.0,
                x1: p.0,
                y0: p.1,
                y1: p.1,
            });
        }
    }
    w.padded(0.04 * extent).non_degenerate(1.0)
}

/// The rings of a multipolygon (outer rings and holes alike), cleaned and clipped to `w`.
pub(crate) fn rings_of(mp: &MultiPolygon<f64>, w: &Window) -> Vec<Vec<Pt>> {
    let mut out = Vec::new();
    for poly in &mp.0 {
        for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
            let r = clip_ring(&clean_ring(ring.0.iter().map(|c| (c.x, c.y))), w);
            if !r.is_empty() {
                out.push(r);
            }
        }
    }
    out
}

/// A ring of coordinates as a closed polyline (first point repeated), cleaned.
pub(crate) fn closed(ring: &[Coord<f64>]) -> Vec<Pt> {
    let mut r = clean_ring(ring.iter().map(|c| (c.x, c.y)));
    if let Some(&p) = r.first() {
        r.push(p);
    }
    r
}

/// The circle of radius `r` around `c` as a closed polyline.
pub(crate) fn circle(c: Pt, r: f64) -> Vec<Pt> {
    const N: usize = 64;
    (0..=N)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / N as f64;
            (c.0 + r * t.cos(), c.1 + r * t.sin())
        })
        .collect()
}

/// The points of a polyline without those closer than `min_step` to the last one kept (the last
/// point is always kept). Pixel coordinates are whole numbers, so a path of many tiny steps
/// would otherwise be drawn as a staircase.
pub(crate) fn decimate(pts: impl IntoIterator<Item = Pt>, min_step: f64) -> Vec<Pt> {
    let mut out: Vec<Pt> = Vec::new();
    let mut pending: Option<Pt> = None;
    for p in pts {
        match out.last() {
            Some(&q) if (p.0 - q.0).hypot(p.1 - q.1) < min_step => pending = Some(p),
            _ => {
                out.push(p);
                pending = None;
            }
        }
    }
    out.extend(pending);
    out
}

/// A line style.
pub(crate) fn stroke(c: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: c.to_rgba(),
        filled: false,
        stroke_width: width,
    }
}

/// Where a panel's data went: the data window shown and the pixel ranges of the plotting area.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Mapping {
    pub(crate) view: Window,
    pub(crate) x_px: std::ops::Range<i32>,
    pub(crate) y_px: std::ops::Range<i32>,
}

impl Mapping {
    /// The pixel nearest to data point `p`.
    #[cfg(test)]
    pub(crate) fn pixel(&self, p: Pt) -> (i32, i32) {
        let fx = (p.0 - self.view.x0) / self.view.width();
        let fy = (self.view.y1 - p.1) / self.view.height();
        let span = |r: &std::ops::Range<i32>| f64::from(r.end - r.start);
        (
            self.x_px.start + (fx * span(&self.x_px)).round() as i32,
            self.y_px.start + (fy * span(&self.y_px)).round() as i32,
        )
    }
}

/// One partition picture's inputs.
pub(crate) struct Scene<'a> {
    pub(crate) title: String,
    pub(crate) region: &'a Region,
    pub(crate) swarm: &'a Swarm,
    pub(crate) evaluation: &'a Evaluation,
    pub(crate) paths: Option<&'a [Vec<Coord<f64>>]>,
    pub(crate) window: Window,
    /// Second axes in degrees (top: longitude, right: latitude), for geographic scenarios.
    pub(crate) degrees: Option<DegreeAxes>,
    /// The index shown for (and colouring) the swarm's agent `i`: `ids[i]`; `i` itself without.
    pub(crate) ids: Option<&'a [usize]>,
}

/// The linear map from the local frame's metres to degrees near its origin, for the second axes
/// of [`partition_figure_geo`]: `lon = lon0 + x · deg_per_m_east`, `lat = lat0 + y ·
/// deg_per_m_north` (exact to well below the axis resolution over a field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DegreeAxes {
    /// Longitude of the origin, degrees.
    pub lon0_deg: f64,
    /// Latitude of the origin, degrees.
    pub lat0_deg: f64,
    /// Degrees of longitude per metre east at the origin.
    pub deg_per_m_east: f64,
    /// Degrees of latitude per metre north at the origin.
    pub deg_per_m_north: f64,
}

/// [`partition_figure`] with the agents shown (labelled and coloured) as `ids[i]` instead of
/// their index `i` in `swarm`: a swarm that is part of a larger one, such as the survivors of a
/// run with failures, keeps its agents' numbers and colours.
#[allow(clippy::too_many_arguments)]
pub fn partition_figure_with_ids(
    path: &Path,
    title: &str,
    region: &Region,
    swarm: &Swarm,
    evaluation: &Evaluation,
    paths: Option<&[Vec<Coord<f64>>]>,
    ids: &[usize],
    style: &Style,
) -> Result<(), PlotError> {
    let mut scene = Scene::new(title, region, swarm, evaluation, paths);
    scene.ids = Some(ids);
    save(path, style, &scene)
}

/// [`partition_pair`] with each panel's agents shown as `ids[panel][i]`
/// ([`partition_figure_with_ids`]).
pub fn partition_pair_with_ids(
    path: &Path,
    titles: [&str; 2],
    panels: [(&Region, &Swarm, &Evaluation); 2],
    ids: [&[usize]; 2],
    style: &Style,
) -> Result<(), PlotError> {
    let [(r0, s0, e0), (r1, s1, e1)] = panels;
    let mut pair = Pair([
        Scene::new(titles[0], r0, s0, e0, None),
        Scene::new(titles[1], r1, s1, e1, None),
    ]);
    pair.0[0].ids = Some(ids[0]);
    pair.0[1].ids = Some(ids[1]);
    save(path, style, &pair)
}

/// [`partition_figure`] with second axes in degrees (longitude on top, latitude on the right).
#[allow(clippy::too_many_arguments)]
pub fn partition_figure_geo(
    path: &Path,
    title: &str,
    region: &Region,
    swarm: &Swarm,
    evaluation: &Evaluation,
    paths: Option<&[Vec<Coord<f64>>]>,
    degrees: DegreeAxes,
    style: &Style,
) -> Result<(), PlotError> {
    let mut scene = Scene::new(title, region, swarm, evaluation, paths);
    scene.degrees = Some(degrees);
    save(path, style, &scene)
}

/// The coordinates of a partition picture's plotting area: metres on both axes.
type Metres2d = plotters::coord::cartesian::Cartesian2d<
    plotters::coord::types::RangedCoordf64,
    plotters::coord::types::RangedCoordf64,
>;

/// Pixel sizes of the layout.
const MARGIN_PX: u32 = 12;
const X_LABEL_PX: u32 = 40;
const Y_LABEL_PX: u32 = 56;
const TITLE_PX: f64 = 20.0;

impl<'a> Scene<'a> {
    /// The index shown for the swarm's agent `i` ([`Scene::ids`]).
    fn id(&self, i: usize) -> usize {
        self.ids.and_then(|ids| ids.get(i).copied()).unwrap_or(i)
    }

    pub(crate) fn new(
        title: &str,
        region: &'a Region,
        swarm: &'a Swarm,
        evaluation: &'a Evaluation,
        paths: Option<&'a [Vec<Coord<f64>>]>,
    ) -> Self {
        let agents = marks(swarm).into_iter().map(|m| m.q);
        let travelled = paths
            .unwrap_or_default()
            .iter()
            .flatten()
            .map(|c| (c.x, c.y));
        Self {
            title: title.to_owned(),
            region,
            swarm,
            evaluation,
            paths,
            window: window(region, agents.chain(travelled)),
            degrees: None,
            ids: None,
        }
    }

    /// Draws the picture (title, axes, contents) filling `area`; returns where the data went.
    pub(crate) fn draw_panel<DB: FillBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<Mapping, DrawError> {
        let area = if self.title.is_empty() {
            area.clone()
        } else {
            area.titled(&self.title, font::text(TITLE_PX))?
        };
        let (w, h) = area.dim_in_pixel();
        let plot_w = w.saturating_sub(2 * MARGIN_PX + Y_LABEL_PX).max(1);
        let plot_h = h.saturating_sub(2 * MARGIN_PX + X_LABEL_PX).max(1);
        let view = self
            .window
            .with_aspect(f64::from(plot_w) / f64::from(plot_h));
        let Some(d) = self.degrees else {
            let mut chart = ChartBuilder::on(&area)
                .margin(MARGIN_PX)
                .x_label_area_size(X_LABEL_PX)
                .y_label_area_size(Y_LABEL_PX)
                .build_cartesian_2d(view.x0..view.x1, view.y0..view.y1)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("x [m]")
                .y_desc("y [m]")
                .label_style(font::text(13.0))
                .axis_desc_style(font::text(15.0))
                .draw()?;
            return self.finish(chart.plotting_area(), view);
        };
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN_PX)
            .x_label_area_size(X_LABEL_PX)
            .y_label_area_size(Y_LABEL_PX)
            .top_x_label_area_size(X_LABEL_PX)
            .right_y_label_area_size(Y_LABEL_PX + 24)
            .build_cartesian_2d(view.x0..view.x1, view.y0..view.y1)?
            .set_secondary_coord(
                d.lon0_deg + view.x0 * d.deg_per_m_east..d.lon0_deg + view.x1 * d.deg_per_m_east,
                d.lat0_deg + view.y0 * d.deg_per_m_north..d.lat0_deg + view.y1 * d.deg_per_m_north,
            );
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (east) [m]")
            .y_desc("y (north) [m]")
            .label_style(font::text(13.0))
            .axis_desc_style(font::text(15.0))
            .draw()?;
        chart
            .configure_secondary_axes()
            .x_desc("longitude [°]")
            .y_desc("latitude [°]")
            .x_labels(5)
            .y_labels(5)
            .x_label_formatter(&|v| format!("{v:.4}"))
            .y_label_formatter(&|v| format!("{v:.4}"))
            .label_style(font::text(13.0))
            .axis_desc_style(font::text(15.0))
            .draw()?;
        self.finish(chart.plotting_area(), view)
    }

    /// Fills the plotting area and draws the contents; returns where the data went.
    fn finish<DB: FillBackend>(
        &self,
        plot: &DrawingArea<DB, Metres2d>,
        view: Window,
    ) -> Result<Mapping, DrawError> {
        plot.fill(&OUTSIDE)?;
        let m_per_px = view.width() / f64::from(plot.dim_in_pixel().0.max(1));
        self.draw_contents(plot, &view, m_per_px)?;
        let (x_px, y_px) = plot.get_pixel_range();
        Ok(Mapping { view, x_px, y_px })
    }

    fn draw_contents<DB: FillBackend>(
        &self,
        plot: &DrawingArea<DB, Metres2d>,
        view: &Window,
        m_per_px: f64,
    ) -> Result<(), DrawError> {
        let region = self.region.multi_polygon();
        let region_rings = rings_of(region, view);
        plot.draw(&RingFill::new(region_rings.clone(), NEUTRAL))?;

        let reports = &self.evaluation.agents;
        // Cells.
        let mut edges: Vec<Vec<Pt>> = Vec::new();
        for (i, report) in reports.iter().enumerate() {
            let rings = rings_of(&report.cell, view);
            edges.extend(rings.iter().cloned());
            let fill = RingFill::new(rings, palette::agent_fill(self.id(i)));
            if !fill.is_empty() {
                plot.draw(&fill)?;
            }
        }
        // Ties: a pale fill hatched in the tied agents' colours.
        let spacing = 7.0 * m_per_px;
        for tie in &self.evaluation.ties {
            let rings = rings_of(&tie.region, view);
            if rings.is_empty() {
                continue;
            }
            edges.extend(rings.iter().cloned());
            plot.draw(&RingFill::new(rings.clone(), TIE_FILL))?;
            for (k, a, b) in hatch(&rings, spacing) {
                let who = if tie.agents.is_empty() {
                    None
                } else {
                    tie.agents
                        .get(k.rem_euclid(tie.agents.len() as i64) as usize)
                };
                let colour = who.map_or(CELL_EDGE, |&j| palette::agent(self.id(j)));
                plot.draw(&PathElement::new(vec![a, b], stroke(colour, 1)))?;
            }
        }
        for ring in edges {
            let mut r = ring;
            if let Some(&p) = r.first() {
                r.push(p);
            }
            plot.draw(&PathElement::new(r, stroke(CELL_EDGE, 1)))?;
        }
        // Footprints: nominal dashed, guaranteed solid.
        for (i, report) in reports.iter().enumerate() {
            let colour = palette::agent(self.id(i));
            let tol = &self.evaluation.tolerance;
            for piece in clip_polyline(&closed(&report.footprint.ring(tol)), view) {
                for dash in dashes(&piece, 6.0 * m_per_px, 4.0 * m_per_px) {
                    plot.draw(&PathElement::new(dash, stroke(colour, 1)))?;
                }
            }
            for piece in clip_polyline(&closed(&report.guaranteed_footprint.ring(tol)), view) {
                plot.draw(&PathElement::new(piece, stroke(colour, 2)))?;
            }
        }
        // Paths travelled.
        if let Some(paths) = self.paths {
            for (i, p) in paths.iter().enumerate() {
                let pts = decimate(p.iter().map(|c| (c.x, c.y)), 4.0 * m_per_px);
                for piece in clip_polyline(&pts, view) {
                    plot.draw(&PathElement::new(
                        piece,
                        stroke(palette::agent(self.id(i)), 2),
                    ))?;
                }
            }
        }
        // Region outline, holes included.
        for ring in &region_rings {
            let mut r = ring.clone();
            r.push(ring[0]);
            plot.draw(&PathElement::new(r, stroke(INK, 2)))?;
        }
        // Uncertainty disks and markers.
        let label = font::text(14.0);
        for (i, m) in marks(self.swarm).iter().enumerate() {
            if !view.contains(m.q) {
                continue;
            }
            let colour = palette::agent(self.id(i));
            if m.radius_m > 0.0 && m.radius_m.is_finite() {
                let ring = decimate(circle(m.q, m.radius_m), 2.0 * m_per_px);
                for piece in clip_polyline(&ring, view) {
                    plot.draw(&PathElement::new(piece, stroke(colour, 1)))?;
                }
            }
            plot.draw(
                &(EmptyElement::at(m.q)
                    + Polygon::new(marker_outline(self.id(i)), colour.filled())
                    + PathElement::new(closed_outline(self.id(i)), stroke(INK, 1))
                    + Text::new(self.id(i).to_string(), (7, -18), label.clone())),
            )?;
        }
        Ok(())
    }
}

impl Figure for Scene<'_> {
    fn draw<DB: FillBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&palette::BACKGROUND)?;
        self.draw_panel(root)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use gvcover_geometry::{Density, Tolerance};
    use gvcover_partition::{PtzAgent, evaluate_ptz};
    use gvcover_sensing::{
        ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, Uncertainty,
    };
    use plotters::backend::{BitMapBackend, RGBPixel};
    use plotters::drawing::IntoDrawingArea;

    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    fn agent(x: f64, y: f64) -> PtzAgent {
        PtzAgent {
            pose: PtzPose {
                q: c(x, y),
                z_m: 1.5,
                pan_rad: 0.0,
                tilt_rad: 0.0,
                half_fov_rad: 25f64.to_radians(),
            },
            uncertainty: Uncertainty {
                horizontal_m: 0.05,
                vertical_m: 0.05,
            },
        }
    }

    #[test]
    fn pixels_follow_cells_neutral_zone_and_holes() {
        crate::font::ensure_registered().unwrap();
        let region = Region::new(
            vec![c(0.0, 0.0), c(6.0, 0.0), c(6.0, 6.0), c(0.0, 6.0)],
            vec![vec![c(4.5, 4.5), c(5.5, 4.5), c(5.5, 5.5), c(4.5, 5.5)]],
        )
        .unwrap();
        let camera = PtzCamera {
            limits: PtzLimits {
                z_min_m: 0.3,
                z_max_m: 2.3,
                tilt_max_rad: 0.5,
                half_fov_min_rad: 0.26,
                half_fov_max_rad: 0.61,
            },
            footprint: FootprintModel::Paper,
            erosion: ErosionMode::Paper,
        };
        let agents = vec![agent(1.5, 1.5), agent(4.0, 2.5)];
        let tol = Tolerance::for_extent(region.extent());
        let e = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol).unwrap();
        let swarm = Swarm::Ptz { camera, agents };
        let scene = Scene::new("", &region, &swarm, &e, None);
        let (w, h) = (400u32, 400u32);
        let mut buf = vec![0u8; 3 * (w * h) as usize];
        let mapping = {
            let root = BitMapBackend::<RGBPixel>::with_buffer_and_format(&mut buf, (w, h))
                .unwrap()
                .into_drawing_area();
            root.fill(&palette::BACKGROUND).unwrap();
            let m = scene.draw_panel(&root).unwrap();
            root.present().unwrap();
            m
        };
        let at = |p: Pt| {
            let (x, y) = mapping.pixel(p);
            let k = 3 * (y as usize * w as usize + x as usize);
            RGBColor(buf[k], buf[k + 1], buf[k + 2])
        };
        // Half-way between the agent and the edge of its cell (away from the marker).
        assert_eq!(at((1.5, 1.9)), palette::agent_fill(0));
        assert_eq!(at((4.0, 2.1)), palette::agent_fill(1));
        // The neutral zone is white, the hole and the outside grey.
        assert_eq!(at((3.0, 5.0)), NEUTRAL);
        assert_eq!(at((5.0, 5.0)), OUTSIDE);
        assert_eq!(at((-0.1, 3.0)), OUTSIDE);
    }

    #[test]
    fn window_ignores_agents_absurdly_far_away() {
        let region = Region::new(
            vec![c(0.0, 0.0), c(1.0, 0.0), c(1.0, 1.0), c(0.0, 1.0)],
            vec![],
        )
        .unwrap();
        let w = window(&region, [(1e12, 0.0), (2.0, 0.5), (f64::NAN, 1.0)]);
        assert!(w.x1 > 2.0 && w.x1 < 2.2, "{w:?}");
        assert!(w.x0 < 0.0 && w.x0 > -0.1, "{w:?}");
    }
}
