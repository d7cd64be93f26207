//! The 3-D view.

use gvcover_control::Swarm;
use gvcover_partition::DiskPartitionKind;
use gvcover_plot::{Style, palette, view_3d};

use crate::common::*;

#[test]
fn ground_cells_and_agents_at_altitude() {
    let region = region_with_hole();
    let swarm = ptz_swarm();
    let e = evaluate(&region, &swarm);
    let style = Style::default();
    let (svg, png) = both_formats("view3d", &style, |p| {
        view_3d(p, "3-D", &region, &swarm, &e, &style)
    });
    for i in 0..3 {
        assert_eq!(
            polygons_filled(&svg, palette::agent_fill(i)),
            1,
            "agent {i}"
        );
        assert!(
            count_pixels(&png, palette::agent_fill(i)) > 100,
            "agent {i}"
        );
    }
    assert_eq!(polygons_filled(&svg, palette::agent_fill(4)), 0);
    assert!(has_text(&svg, "3-D") && texts(&svg).iter().any(|t| t.ends_with(" m")));
}

#[test]
fn disk_swarms_and_empty_swarms_are_drawn_on_the_ground() {
    let region = region_with_hole();
    let style = Style {
        width: 300,
        height: 300,
    };
    let swarm = disk_swarm(DiskPartitionKind::Gv);
    let e = evaluate(&region, &swarm);
    both_formats("view3d-disk", &style, |p| {
        view_3d(p, "", &region, &swarm, &e, &style)
    });
    let none = Swarm::Disk {
        partition: DiskPartitionKind::Gv,
        agents: vec![],
    };
    let e = evaluate(&region, &none);
    both_formats("view3d-none", &style, |p| {
        view_3d(p, "", &region, &none, &e, &style)
    });
}
