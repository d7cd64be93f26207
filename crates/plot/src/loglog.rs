//! Log-log charts: quantities that span decades (run time against swarm size), with solid or
//! dashed lines and circle or cross markers.

use std::path::Path;

use plotters::chart::{ChartBuilder, SeriesLabelPosition};
use plotters::coord::Shift;
use plotters::coord::combinators::IntoLogRange;
use plotters::drawing::DrawingArea;
use plotters::element::{Circle, Cross, Drawable, PointCollection};
use plotters::series::{DashedLineSeries, LineSeries};
use plotters::style::{Color, RGBColor};
use plotters_backend::{BackendCoord, BackendStyle, DrawingBackend, DrawingErrorKind};

use crate::chart::Chart;
use crate::fill::FillBackend;
use crate::output::{DrawError, Figure, save};
use crate::palette::{self, INK};
use crate::partition::stroke;
use crate::{PlotError, Style, font};

/// One named line of a [`log_log_chart`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LogSeries {
    /// The legend entry; an empty name has none.
    pub name: String,
    /// The points `(x, y)`, joined in the order given. A point with a coordinate that is not
    /// positive and finite cannot be shown on a logarithmic axis: it is left out, and the line
    /// is broken there.
    pub points: Vec<(f64, f64)>,
    /// The colour: agent colour `colour` of the [`palette`] (it cycles).
    pub colour: usize,
    /// A dashed line (a reference curve, say) instead of a solid one.
    pub dashed: bool,
    /// Marks each point: crosses (×) on a dashed series, filled circles on a solid one.
    pub markers: bool,
}

/// Several named series on logarithmic axes (base 10), with axis labels and a legend.
///
/// The axes span the positive finite points of all series with a margin of a factor 1.3 on
/// each side, widened to the enclosing powers of ten when that range would show fewer than two
/// of them (so that every axis has labelled ticks); ticks are labelled `10ⁿ`. With no valid
/// point at all (`series` empty, say) the figure is still written, with empty axes from 1 to
/// 10. A series without a valid point draws nothing and has no legend entry. The legend goes
/// into the corner of the plotting area that the data crowds least. The format follows the
/// extension: `.svg` or `.png`.
pub fn log_log_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[LogSeries],
    style: &Style,
) -> Result<(), PlotError> {
    let chart = Chart {
        title,
        x_label,
        y_label,
        series,
    };
    save(path, style, &chart)
}

/// Whether `p` can be placed on log-log axes.
fn valid(p: (f64, f64)) -> bool {
    p.0 > 0.0 && p.0.is_finite() && p.1 > 0.0 && p.1.is_finite()
}

/// The runs of consecutive valid points of a series: the pieces of its line.
type Pieces = Vec<Vec<(f64, f64)>>;

/// The runs of consecutive valid points of `points`.
fn pieces(points: &[(f64, f64)]) -> Pieces {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for &p in points {
        if valid(p) {
            if let Some(last) = out.last_mut() {
                last.push(p);
            }
        } else if out.last().is_some_and(|l| !l.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|p| !p.is_empty());
    out
}

/// The margin on each side of the data, as a factor.
const MARGIN: f64 = 1.3;

/// The axis range of the values `lo..=hi` (positive, finite, `lo <= hi`): `lo / MARGIN` to
/// `hi * MARGIN`, widened to the enclosing powers of ten if that holds fewer than two of them.
pub(crate) fn axis_range(lo: f64, hi: f64) -> (f64, f64) {
    let (a, b) = (lo / MARGIN, hi * MARGIN);
    let (first, last) = (a.log10().ceil(), b.log10().floor());
    if last - first >= 1.0 {
        (a, b)
    } else {
        (
            10f64.powf(lo.log10().floor()).min(a),
            10f64.powf(hi.log10().ceil()).max(b),
        )
    }
}

/// `10ⁿ` for a power of ten, else the value with three significant digits.
pub(crate) fn tick_label(v: f64) -> String {
    const SUPERSCRIPTS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let k = v.log10().round();
    if (v / 10f64.powf(k) - 1.0).abs() > 1e-9 || !k.is_finite() {
        let decimals = (2.0 - v.abs().log10().floor()).clamp(0.0, 12.0) as usize;
        let s = format!("{v:.decimals$}");
        return if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        };
    }
    let mut s = String::from("10");
    if k < 0.0 {
        s.push('⁻');
    }
    for d in format!("{}", k.abs()).chars() {
        if let Some(i) = d.to_digit(10) {
            s.push(SUPERSCRIPTS[i as usize]);
        }
    }
    s
}

/// The size of a legend entry's swatch, pixels: the line is this long, the marker centred on it.
const SWATCH: i32 = 32;

/// A legend entry's picture: a short solid or dashed line, with the series' marker on it.
struct Swatch {
    at: BackendCoord,
    colour: RGBColor,
    dashed: bool,
    markers: bool,
}

impl<'a> PointCollection<'a, BackendCoord> for &'a Swatch {
    type Point = &'a BackendCoord;
    type IntoIter = std::iter::Once<&'a BackendCoord>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for Swatch {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        let line = stroke(self.colour, 2);
        if self.dashed {
            // Three dashes, about as on the chart.
            for k in 0..3 {
                let x0 = x + 12 * k;
                backend.draw_line((x0, y), (x0 + 8, y), &line)?;
            }
        } else {
            backend.draw_line((x, y), (x + SWATCH, y), &line)?;
        }
        if self.markers {
            let c = (x + SWATCH / 2, y);
            if self.dashed {
                draw_cross(backend, c, &line)?;
            } else {
                backend.draw_circle(c, 4, &self.colour.filled(), true)?;
            }
        }
        Ok(())
    }
}

/// The dashes of a dashed series: this many pixels drawn, ...
const DASH: i32 = 9;
/// ... then this many left out.
const GAP: i32 = 5;

/// Half the size of a cross marker, pixels.
const CROSS: i32 = 5;

fn draw_cross<DB: DrawingBackend, S: BackendStyle>(
    backend: &mut DB,
    (x, y): BackendCoord,
    style: &S,
) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
    backend.draw_line((x - CROSS, y - CROSS), (x + CROSS, y + CROSS), style)?;
    backend.draw_line((x - CROSS, y + CROSS), (x + CROSS, y - CROSS), style)
}

/// The corner of the unit square (`x` right, `y` up) where a `w × h` box covers the fewest of
/// `samples`; ties go to the first of upper left, lower right, upper right, lower left.
pub(crate) fn emptiest_corner(samples: &[(f64, f64)], w: f64, h: f64) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperLeft, (0.0, 1.0 - h)),
        (SeriesLabelPosition::LowerRight, (1.0 - w, 0.0)),
        (SeriesLabelPosition::UpperRight, (1.0 - w, 1.0 - h)),
        (SeriesLabelPosition::LowerLeft, (0.0, 0.0)),
    ];
    let mut best = (SeriesLabelPosition::UpperLeft, usize::MAX);
    for (position, (x0, y0)) in corners {
        let covered = samples
            .iter()
            .filter(|&&(x, y)| (x0..=x0 + w).contains(&x) && (y0..=y0 + h).contains(&y))
            .count();
        if covered < best.1 {
            best = (position, covered);
        }
    }
    best.0
}

/// Points along the drawn lines and markers, in the unit square of the log axes `(x0..x1) ×
/// (y0..y1)`, for [`emptiest_corner`].
fn samples(pieces: &[Vec<(f64, f64)>], x: (f64, f64), y: (f64, f64)) -> Vec<(f64, f64)> {
    let unit = |p: (f64, f64)| {
        (
            (p.0 / x.0).ln() / (x.1 / x.0).ln(),
            (p.1 / y.0).ln() / (y.1 / y.0).ln(),
        )
    };
    let mut out = Vec::new();
    for piece in pieces {
        let u: Vec<(f64, f64)> = piece.iter().map(|&p| unit(p)).collect();
        out.extend(u.iter().copied());
        for w in u.windows(2) {
            for k in 1..40 {
                let t = f64::from(k) / 40.0;
                out.push((
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                ));
            }
        }
    }
    out
}

/// The legend's text size, pixels.
const LEGEND_TEXT: f64 = 14.0;

impl Figure for Chart<'_, LogSeries> {
    fn draw<DB: FillBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&palette::BACKGROUND)?;
        let drawn: Vec<(&LogSeries, Pieces)> = self
            .series
            .iter()
            .map(|s| (s, pieces(&s.points)))
            .filter(|(_, p)| !p.is_empty())
            .collect();
        let all = drawn.iter().flat_map(|(_, p)| p.iter().flatten().copied());
        let ((x0, x1), (y0, y1)) = match crate::clip::Window::around(all) {
            Some(w) => (axis_range(w.x0, w.x1), axis_range(w.y0, w.y1)),
            None => ((1.0, 10.0), (1.0, 10.0)),
        };
        let mut builder = ChartBuilder::on(root);
        builder
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72);
        if !self.title.is_empty() {
            builder.caption(self.title, font::text(20.0));
        }
        let mut chart = builder.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
        let label = |v: &f64| tick_label(*v);
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            // Few enough labels that only powers of ten are labelled, the 2..9 multiples being
            // light grid lines.
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&label)
            .y_label_formatter(&label)
            // Larger than in line charts: the exponents are superscripts.
            .label_style(font::text(15.0))
            .axis_desc_style(font::text(16.0))
            .light_line_style(INK.mix(0.06))
            .bold_line_style(INK.mix(0.15))
            .draw()?;
        for (s, pieces) in &drawn {
            let colour = palette::agent(s.colour);
            let line = stroke(colour, 2);
            let mut first = true;
            for piece in pieces {
                let annotation = if s.dashed {
                    chart.draw_series(DashedLineSeries::new(
                        piece.iter().copied(),
                        DASH,
                        GAP,
                        line,
                    ))?
                } else {
                    chart.draw_series(LineSeries::new(piece.iter().copied(), line))?
                };
                if first && !s.name.is_empty() {
                    let (dashed, markers) = (s.dashed, s.markers);
                    annotation.label(s.name.as_str()).legend(move |at| Swatch {
                        at,
                        colour,
                        dashed,
                        markers,
                    });
                }
                first = false;
                if s.markers {
                    if s.dashed {
                        chart.draw_series(piece.iter().map(|&p| Cross::new(p, CROSS, line)))?;
                    } else {
                        chart.draw_series(
                            piece.iter().map(|&p| Circle::new(p, 4, colour.filled())),
                        )?;
                    }
                }
            }
        }
        let names: Vec<&str> = drawn
            .iter()
            .map(|(s, _)| s.name.as_str())
            .filter(|n| !n.is_empty())
            .collect();
        if !names.is_empty() {
            // The legend's size as a fraction of the plotting area, to find room for it.
            let text = font::text(LEGEND_TEXT);
            let mut width = 0u32;
            for n in &names {
                let (w, _) = text
                    .font
                    .box_size(n)
                    .map_err(|e| DrawError(e.to_string()))?;
                width = width.max(w);
            }
            let (area_w, area_h) = chart.plotting_area().dim_in_pixel();
            let w = (f64::from(width) + f64::from(SWATCH + 8) + 25.0) / f64::from(area_w.max(1));
            let h = (names.len() as f64 * LEGEND_TEXT * 1.25 + 25.0) / f64::from(area_h.max(1));
            let all: Pieces = drawn.iter().flat_map(|(_, p)| p.iter().cloned()).collect();
            let position = emptiest_corner(&samples(&all, (x0, x1), (y0, y1)), w, h);
            chart
                .configure_series_labels()
                .position(position)
                .legend_area_size(SWATCH + 8)
                .label_font(text)
                .background_style(palette::BACKGROUND.mix(0.85))
                .border_style(INK)
                .draw()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_points_break_the_line() {
        let p = pieces(&[
            (1.0, 1.0),
            (2.0, 0.0),
            (3.0, 3.0),
            (4.0, 4.0),
            (f64::NAN, 1.0),
            (-1.0, 2.0),
        ]);
        assert_eq!(p, vec![vec![(1.0, 1.0)], vec![(3.0, 3.0), (4.0, 4.0)]]);
    }

    #[test]
    fn ranges_have_a_margin_and_at_least_two_decades_marked() {
        let (a, b) = axis_range(100.0, 3000.0);
        assert!((a - 100.0 / 1.3).abs() < 1e-9 && (b - 3900.0).abs() < 1e-9);
        assert_eq!(axis_range(2.0, 8.0), (1.0, 8.0 * 1.3));
        assert_eq!(axis_range(5.0, 5.0), (1.0, 10.0));
        let (a, b) = axis_range(20.0, 50.0);
        assert_eq!((a, b), (10.0, 100.0));
    }

    #[test]
    fn ticks_are_powers_of_ten() {
        assert_eq!(tick_label(1000.0), "10³");
        assert_eq!(tick_label(1.0), "10⁰");
        assert_eq!(tick_label(0.01), "10⁻²");
        assert_eq!(tick_label(100_000.0), "10⁵");
        assert_eq!(tick_label(2.5), "2.5");
        assert_eq!(tick_label(2345.0), "2345");
        assert_eq!(tick_label(0.0123), "0.0123");
    }

    #[test]
    fn legend_avoids_the_data() {
        // A rising diagonal leaves the upper left and lower right free; the first is preferred.
        let diagonal: Vec<(f64, f64)> = (0..=20)
            .map(|k| (f64::from(k) / 20.0, f64::from(k) / 20.0))
            .collect();
        assert!(matches!(
            emptiest_corner(&diagonal, 0.3, 0.3),
            SeriesLabelPosition::UpperLeft
        ));
        // A flat line at the top leaves the bottom.
        let top: Vec<(f64, f64)> = (0..=20).map(|k| (f64::from(k) / 20.0, 0.9)).collect();
        assert!(matches!(
            emptiest_corner(&top, 0.3, 0.3),
            SeriesLabelPosition::LowerRight
        ));
    }
}
