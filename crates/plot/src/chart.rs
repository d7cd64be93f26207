//! Time-series line charts (the paper's Figs. 10-16, lower halves).

use std::path::Path;

use plotters::chart::{ChartBuilder, SeriesLabelPosition};
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::PathElement;
use plotters::series::LineSeries;
use plotters::style::Color;

use crate::clip::Window;
use crate::fill::FillBackend;
use crate::output::{DrawError, Figure, save};
use crate::palette::{self, INK};
use crate::partition::stroke;
use crate::{PlotError, Style, font};

/// One named line of a [`line_chart`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// The legend entry.
    pub name: String,
    /// The points `(x, y)`, drawn in the order given; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
}

/// Several named series on one pair of axes, with axis labels and a legend; series `k` is drawn
/// in agent colour `k` of the [`palette`]. The axes span the finite points of all
/// series (a unit range when there are none). The format follows the extension: `.svg` or
/// `.png`.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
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

/// A titled chart of named series of type `S` with two axis labels: [`line_chart`]'s and
/// [`crate::log_log_chart`]'s figure, each with its own drawing.
pub(crate) struct Chart<'a, S> {
    pub(crate) title: &'a str,
    pub(crate) x_label: &'a str,
    pub(crate) y_label: &'a str,
    pub(crate) series: &'a [S],
}

impl Figure for Chart<'_, Series> {
    fn draw<DB: FillBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&palette::BACKGROUND)?;
        let finite = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let w = match Window::around(finite) {
            Some(w) => w,
            None => Window {
                x0: 0.0,
                x1: 1.0,
                y0: 0.0,
                y1: 1.0,
            },
        };
        // A little head room above and below the data; degenerate ranges widened.
        let w = Window {
            y0: w.y0 - 0.05 * w.height(),
            y1: w.y1 + 0.05 * w.height(),
            ..w
        }
        .non_degenerate(0.5);
        let mut builder = ChartBuilder::on(root);
        builder
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72);
        if !self.title.is_empty() {
            builder.caption(self.title, font::text(20.0));
        }
        let mut chart = builder.build_cartesian_2d(w.x0..w.x1, w.y0..w.y1)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .label_style(font::text(13.0))
            .axis_desc_style(font::text(15.0))
            .light_line_style(INK.mix(0.06))
            .bold_line_style(INK.mix(0.15))
            .draw()?;
        for (k, s) in self.series.iter().enumerate() {
            let colour = palette::agent(k);
            let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for &p in &s.points {
                if p.0.is_finite() && p.1.is_finite() {
                    if let Some(last) = pieces.last_mut() {
                        last.push(p);
                    }
                } else if pieces.last().is_some_and(|l| !l.is_empty()) {
                    pieces.push(Vec::new());
                }
            }
            let mut labelled = false;
            for piece in pieces.into_iter().filter(|p| !p.is_empty()) {
                let drawn = chart.draw_series(LineSeries::new(piece, stroke(colour, 2)))?;
                if !labelled {
                    labelled = true;
                    drawn.label(s.name.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], stroke(colour, 2))
                    });
                }
            }
        }
        if self.series.iter().any(|s| !s.name.is_empty()) {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .label_font(font::text(14.0))
                .background_style(palette::BACKGROUND.mix(0.85))
                .border_style(INK)
                .draw()?;
        }
        Ok(())
    }
}
