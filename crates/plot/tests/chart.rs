//! Line charts.

use gvcover_plot::{PlotError, Series, Style, line_chart, palette};

use crate::common::*;

#[test]
fn series_are_drawn_in_palette_order_with_a_legend() {
    let series = vec![
        Series {
            name: "coverage".into(),
            points: (0..50)
                .map(|k| (0.1 * f64::from(k), 1.0 - (-0.1 * f64::from(k)).exp()))
                .collect(),
        },
        Series {
            name: "quality ratio".into(),
            points: vec![(0.0, 0.2), (1.0, f64::NAN), (2.0, 0.4), (3.0, 0.5)],
        },
        Series {
            name: "empty".into(),
            points: vec![],
        },
    ];
    let style = Style {
        width: 640,
        height: 480,
    };
    let (svg, png) = both_formats("chart", &style, |p| {
        line_chart(p, "Case 1", "t [s]", "ratio", &series, &style)
    });
    for text in ["Case 1", "t [s]", "ratio", "coverage", "quality ratio"] {
        assert!(has_text(&svg, text), "{text}");
    }
    for k in 0..2 {
        let stroke = format!("stroke=\"{}\"", hex(palette::agent(k)));
        assert!(
            svg.matches(&stroke).count() >= 2,
            "series {k}: line and legend"
        );
        assert!(count_pixels(&png, palette::agent(k)) > 50, "series {k}");
    }
}

#[test]
fn empty_and_constant_charts_are_drawn() {
    let style = Style {
        width: 300,
        height: 200,
    };
    both_formats("chart-empty", &style, |p| {
        line_chart(p, "", "x", "y", &[], &style)
    });
    let flat = [Series {
        name: String::new(),
        points: vec![(1.0, 5.0)],
    }];
    both_formats("chart-flat", &style, |p| {
        line_chart(p, "", "x", "y", &flat, &style)
    });
}

#[test]
fn chart_with_unknown_extension_is_an_error() {
    let dir = scratch("chart-bad");
    let err = line_chart(&dir.join("c.jpeg"), "", "", "", &[], &Style::default()).unwrap_err();
    assert!(matches!(err, PlotError::UnsupportedFormat { .. }), "{err}");
    assert!(listing(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}
