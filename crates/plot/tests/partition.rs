//! Partition pictures.

use gvcover_control::Swarm;
use gvcover_geometry::{Coord, LineString, MultiPolygon, Polygon};
use gvcover_partition::{AgentReport, DiskPartitionKind, Evaluation, Footprint, Tie};
use gvcover_plot::{PlotError, Style, palette, partition_figure, partition_pair};

use crate::common::*;

#[test]
fn fixture_has_ties_empty_cells_and_an_agent_outside() {
    let region = region_with_hole();
    let e = evaluate(&region, &ptz_swarm());
    assert_eq!(e.ties.len(), 1);
    assert_eq!(e.ties[0].agents, vec![0, 1]);
    assert!(
        e.agents[3].cell.0.is_empty(),
        "agent 3 is outside the region"
    );
    assert!(e.agents[4].guaranteed_footprint.is_empty());
    assert!(e.agents[4].cell.0.is_empty());
    for i in 0..3 {
        assert!(!e.agents[i].cell.0.is_empty(), "agent {i}");
    }
}

#[test]
fn partition_figure_has_one_filled_polygon_per_non_empty_cell() {
    let region = region_with_hole();
    let swarm = ptz_swarm();
    let e = evaluate(&region, &swarm);
    let paths: Vec<Vec<Coord<f64>>> = (0..5)
        .map(|i| vec![c(0.5, 0.5 + f64::from(i)), c(1.0, 1.0 + 0.9 * f64::from(i))])
        .collect();
    let style = Style::default();
    let (svg, png) = both_formats("partition", &style, |p| {
        partition_figure(p, "PTZ swarm", &region, &swarm, &e, Some(&paths), &style)
    });
    for (i, report) in e.agents.iter().enumerate() {
        let expected = usize::from(!report.cell.0.is_empty());
        assert_eq!(
            polygons_filled(&svg, palette::agent_fill(i)),
            expected,
            "agent {i}"
        );
        let seen = count_pixels(&png, palette::agent_fill(i));
        if expected == 1 {
            assert!(seen > 500, "agent {i}: {seen} pixels of its cell colour");
        } else {
            assert_eq!(seen, 0, "agent {i} has no cell");
        }
    }
    assert!(has_text(&svg, "PTZ swarm") && has_text(&svg, "x [m]") && has_text(&svg, "y [m]"));
    // The neutral zone is the largest white area inside the plot; the outside is grey.
    assert!(count_pixels(&png, palette::NEUTRAL) > 100_000);
    assert!(count_pixels(&png, palette::OUTSIDE) > 10_000);
    // The tie is filled in its own colour.
    assert_eq!(polygons_filled(&svg, palette::TIE_FILL), 1);
}

#[test]
fn partition_pair_draws_both_panels() {
    let region = region_with_hole();
    let gv = disk_swarm(DiskPartitionKind::Gv);
    let voronoi = disk_swarm(DiskPartitionKind::Voronoi);
    let (egv, evor) = (evaluate(&region, &gv), evaluate(&region, &voronoi));
    // GV cells leave a neutral zone that Voronoi cells do not.
    assert!(egv.neutral_measure > 1.0 && evor.neutral_measure < 1e-6);
    let style = Style {
        width: 1000,
        height: 500,
    };
    let (svg, png) = both_formats("pair", &style, |p| {
        partition_pair(
            p,
            ["Voronoi", "GV"],
            [(&region, &voronoi, &evor), (&region, &gv, &egv)],
            &style,
        )
    });
    for i in 0..4 {
        assert_eq!(
            polygons_filled(&svg, palette::agent_fill(i)),
            2,
            "agent {i}"
        );
    }
    assert!(has_text(&svg, "Voronoi") && has_text(&svg, "GV"));
    // The left half (Voronoi) has its cells' colours, and so has the right half.
    let left_blue = (0..png.height)
        .flat_map(|y| (0..png.width / 2).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let c = palette::agent_fill(0);
            png.rgb(x, y) == (c.0, c.1, c.2)
        })
        .count();
    assert!(left_blue > 1000, "{left_blue}");
}

#[test]
fn zero_agents_draw_the_region_alone() {
    let region = region_with_hole();
    let swarm = Swarm::Ptz {
        camera: camera(),
        agents: vec![],
    };
    let e = evaluate(&region, &swarm);
    let style = Style {
        width: 300,
        height: 300,
    };
    let (svg, _) = both_formats("zero-agents", &style, |p| {
        partition_figure(p, "", &region, &swarm, &e, Some(&[]), &style)
    });
    assert_eq!(polygons_filled(&svg, palette::NEUTRAL), 1);
    assert_eq!(polygons_filled(&svg, palette::agent_fill(0)), 0);
}

fn ring(points: &[(f64, f64)]) -> LineString<f64> {
    LineString::new(points.iter().map(|&(x, y)| Coord { x, y }).collect())
}

#[test]
fn degenerate_rings_and_far_agents_do_not_panic() {
    let region = region_with_hole();
    let swarm = disk_swarm(DiskPartitionKind::Gv);
    let mut e = evaluate(&region, &swarm);
    let junk = MultiPolygon::new(vec![
        Polygon::new(ring(&[]), vec![]),
        Polygon::new(ring(&[(1.0, 1.0), (2.0, 2.0)]), vec![]),
        Polygon::new(
            ring(&[(f64::NAN, 1.0), (2.0, f64::INFINITY), (3.0, 3.0)]),
            vec![],
        ),
        Polygon::new(ring(&[(1e300, 0.0), (-1e300, 0.0), (0.0, 1e300)]), vec![]),
    ]);
    e.agents[0].cell = junk.clone();
    e.agents[1].footprint = Footprint::Ring(vec![
        Coord {
            x: f64::NAN,
            y: 0.0
        };
        3
    ]);
    e.agents[2].guaranteed_footprint = Footprint::Empty;
    e.agents.push(AgentReport {
        quality: None,
        footprint: Footprint::Empty,
        guaranteed_footprint: Footprint::Empty,
        cell: MultiPolygon::new(vec![]),
        cell_measure: 0.0,
        covered_measure: 0.0,
    });
    e.ties.push(Tie {
        agents: vec![],
        quality: 0.5,
        measure: 0.0,
        region: junk,
    });
    let mut far = swarm.clone();
    if let Swarm::Disk { agents, .. } = &mut far {
        agents[3].q = Coord { x: 1e15, y: -1e15 };
        agents[2].uncertainty_m = f64::INFINITY;
    }
    let paths = vec![vec![
        Coord {
            x: f64::NAN,
            y: 0.0,
        },
        Coord { x: 1e200, y: 1.0 },
    ]];
    let style = Style {
        width: 200,
        height: 200,
    };
    let (svg, _) = both_formats("degenerate", &style, |p| {
        partition_figure(p, "degenerate", &region, &far, &e, Some(&paths), &style)
    });
    // The huge triangle is clipped to the window, the rest of the junk dropped.
    assert_eq!(polygons_filled(&svg, palette::agent_fill(0)), 1);
}

#[test]
fn unknown_extension_and_bad_size_are_errors_and_write_nothing() {
    let region = region_with_hole();
    let swarm = ptz_swarm();
    let e = evaluate(&region, &swarm);
    let dir = scratch("bad-input");
    let err = partition_figure(
        &dir.join("f.pdf"),
        "",
        &region,
        &swarm,
        &e,
        None,
        &Style::default(),
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::UnsupportedFormat { .. }), "{err}");
    assert!(err.to_string().contains(".svg or .png"), "{err}");
    let err = partition_figure(
        &dir.join("noext"),
        "",
        &region,
        &swarm,
        &e,
        None,
        &Style::default(),
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::UnsupportedFormat { .. }), "{err}");
    let tiny = Style {
        width: 0,
        height: 100,
    };
    let err =
        partition_figure(&dir.join("f.png"), "", &region, &swarm, &e, None, &tiny).unwrap_err();
    assert!(
        matches!(err, PlotError::InvalidSize { width: 0, .. }),
        "{err}"
    );
    let err = partition_figure(
        &dir.join("missing/f.svg"),
        "",
        &region,
        &swarm,
        &e,
        None,
        &Style::default(),
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }), "{err}");
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_existing_figure_is_replaced_whole() {
    let region = region_with_hole();
    let swarm = ptz_swarm();
    let e = evaluate(&region, &swarm);
    let dir = scratch("replace");
    let path = dir.join("f.svg");
    std::fs::write(&path, "old").unwrap();
    partition_figure(&path, "new", &region, &swarm, &e, None, &Style::default()).unwrap();
    assert!(has_text(&std::fs::read_to_string(&path).unwrap(), "new"));
    assert_eq!(listing(&dir), vec!["f.svg"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_evaluation_shorter_than_the_swarm_is_drawn_up_to_its_length() {
    let region = region_with_hole();
    let swarm = ptz_swarm();
    let mut e = evaluate(&region, &swarm);
    e.agents.truncate(1);
    let e = Evaluation { ties: vec![], ..e };
    let style = Style {
        width: 300,
        height: 300,
    };
    let (svg, _) = both_formats("short", &style, |p| {
        partition_figure(p, "", &region, &swarm, &e, None, &style)
    });
    assert_eq!(polygons_filled(&svg, palette::agent_fill(0)), 1);
    assert_eq!(polygons_filled(&svg, palette::agent_fill(2)), 0);
}

#[test]
fn the_smallest_pictures_are_drawn_without_panicking() {
    let region = region_with_hole();
    let swarm = ptz_swarm();
    let e = evaluate(&region, &swarm);
    let style = Style {
        width: Style::MIN_SIDE,
        height: Style::MIN_SIDE,
    };
    let cases: Vec<(f64, f64)> = (0..30).map(|k| (f64::from(k), 1.0)).collect();
    let series = [gvcover_plot::Series {
        name: "s".into(),
        points: vec![(0.0, 0.0), (1.0, 1.0)],
    }];
    let frames = [(swarm.clone(), e.clone())];
    both_formats("tiny", &style, |p| {
        partition_figure(p, "a long title", &region, &swarm, &e, None, &style)?;
        partition_pair(
            p,
            ["a", "b"],
            [(&region, &swarm, &e), (&region, &swarm, &e)],
            &style,
        )?;
        gvcover_plot::hyperbola_panels(p, &cases, &style)?;
        gvcover_plot::line_chart(p, "title", "x", "y", &series, &style)?;
        gvcover_plot::view_3d(p, "title", &region, &swarm, &e, &style)
    });
    let dir = scratch("tiny-gif");
    gvcover_plot::animation(&dir.join("a.gif"), "t", &region, &frames, 10, &style).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}
