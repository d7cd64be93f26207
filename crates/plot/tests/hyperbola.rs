//! GV boundary panels.

use gvcover_plot::{Style, hyperbola_panels, palette};

use crate::common::*;

#[test]
fn one_panel_per_case_with_its_caption_and_regions() {
    let cases = [
        (2.0, 0.5),
        (2.0, 1.5),
        (1.0, 1.5),
        (2.0, 0.0),
        (f64::NAN, 1.0),
    ];
    let style = Style::default();
    let (svg, png) = both_formats("hyperbola", &style, |p| hyperbola_panels(p, &cases, &style));
    for caption in [
        "d = 2.00, r_i + r_j = 0.50",
        "d = 2.00, r_i + r_j = 1.50",
        "d = 1.00, r_i + r_j = 1.50",
        "d = 2.00, r_i + r_j = 0.00",
    ] {
        assert!(has_text(&svg, caption), "{caption}");
    }
    // The three cases with d > r_i + r_j shade both regions; the overlapping one says so.
    assert_eq!(polygons_filled(&svg, palette::agent_fill(0)), 3);
    assert_eq!(polygons_filled(&svg, palette::agent_fill(1)), 3);
    let notes = texts(&svg);
    assert_eq!(
        notes
            .iter()
            .filter(|t| *t == "disks overlap: no GV boundary")
            .count(),
        2
    );
    assert!(count_pixels(&png, palette::agent_fill(0)) > 1000);
}

#[test]
fn no_cases_give_a_labelled_blank_figure() {
    let style = Style {
        width: 200,
        height: 100,
    };
    let (svg, _) = both_formats("hyperbola-empty", &style, |p| {
        hyperbola_panels(p, &[], &style)
    });
    assert!(has_text(&svg, "no cases"));
}
