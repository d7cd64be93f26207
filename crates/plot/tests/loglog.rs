//! Log-log charts.

use gvcover_plot::{LogSeries, PlotError, Style, log_log_chart, palette};

use crate::common::*;

fn style() -> Style {
    Style {
        width: 640,
        height: 480,
    }
}

#[test]
fn solid_and_dashed_series_with_markers_and_a_legend() {
    let series = vec![
        LogSeries {
            name: "measured".into(),
            points: vec![(100.0, 15.0), (300.0, 46.0), (1000.0, 156.0)],
            colour: 0,
            dashed: false,
            markers: true,
        },
        LogSeries {
            name: "reference".into(),
            points: vec![(100.0, 0.29), (1000.0, 28.6)],
            colour: 2,
            dashed: true,
            markers: true,
        },
    ];
    let (svg, png) = both_formats("loglog", &style(), |p| {
        log_log_chart(
            p,
            "Scale",
            "agents N",
            "median time (ms)",
            &series,
            &style(),
        )
    });
    for text in [
        "Scale",
        "agents N",
        "median time (ms)",
        "measured",
        "reference",
        "10²",
        "10³",
    ] {
        assert!(has_text(&svg, text), "{text}: {:?}", texts(&svg));
    }
    for k in [0, 2] {
        assert!(
            count_pixels(&png, palette::agent(k)) > 50,
            "series colour {k}"
        );
    }
}

#[test]
fn invalid_points_are_left_out_without_an_error() {
    let series = [
        LogSeries {
            name: "with invalid points".into(),
            points: vec![
                (0.0, 1.0),
                (1.0, -2.0),
                (f64::NAN, 3.0),
                (10.0, f64::INFINITY),
                (10.0, 10.0),
                (100.0, 50.0),
            ],
            colour: 1,
            dashed: false,
            markers: true,
        },
        LogSeries {
            name: "nothing valid".into(),
            points: vec![(0.0, 0.0), (-1.0, f64::NAN)],
            colour: 3,
            dashed: true,
            markers: true,
        },
    ];
    let dir = scratch("loglog-invalid");
    let path = dir.join("c.png");
    log_log_chart(&path, "", "x", "y", &series, &style()).unwrap();
    let png = Picture::read(&path);
    assert!(count_pixels(&png, palette::agent(1)) > 50);
    // A series with no valid point draws nothing, legend included.
    assert_eq!(count_pixels(&png, palette::agent(3)), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn empty_chart_is_still_written() {
    let (svg, _) = both_formats("loglog-empty", &style(), |p| {
        log_log_chart(p, "", "x", "y", &[], &style())
    });
    // The default axes, 1 to 10.
    assert!(
        has_text(&svg, "10⁰") && has_text(&svg, "10¹"),
        "{:?}",
        texts(&svg)
    );
    let single = [LogSeries {
        name: "one point".into(),
        points: vec![(5.0, 5.0)],
        ..LogSeries::default()
    }];
    both_formats("loglog-single", &style(), |p| {
        log_log_chart(p, "", "x", "y", &single, &style())
    });
}

#[test]
fn log_log_chart_with_unknown_extension_is_an_error() {
    let dir = scratch("loglog-bad");
    let err = log_log_chart(&dir.join("c.gif"), "", "", "", &[], &style()).unwrap_err();
    assert!(matches!(err, PlotError::UnsupportedFormat { .. }), "{err}");
    assert!(listing(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}
