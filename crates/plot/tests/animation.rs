//! Animated GIFs.

use gvcover_control::Swarm;
use gvcover_plot::{PlotError, Style, animation};

use crate::common::*;

fn frames_of_a_moving_swarm(n: usize) -> Vec<(Swarm, gvcover_partition::Evaluation)> {
    let region = region_with_hole();
    (0..n)
        .map(|k| {
            let mut swarm = ptz_swarm();
            if let Swarm::Ptz { agents, .. } = &mut swarm {
                for a in agents.iter_mut() {
                    a.pose.q.x += 0.2 * k as f64;
                    a.pose.q.y += 0.1 * k as f64;
                }
            }
            let e = evaluate(&region, &swarm);
            (swarm, e)
        })
        .collect()
}

fn decode(path: &std::path::Path) -> Vec<(u16, u16, u16)> {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options
        .read_info(std::fs::File::open(path).unwrap())
        .unwrap();
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        frames.push((frame.width, frame.height, frame.delay));
    }
    frames
}

#[test]
fn one_gif_frame_per_state() {
    let region = region_with_hole();
    let frames = frames_of_a_moving_swarm(4);
    let dir = scratch("animation");
    let path = dir.join("run.gif");
    let style = Style {
        width: 320,
        height: 240,
    };
    animation(&path, "run", &region, &frames, 120, &style).unwrap();
    assert_eq!(listing(&dir), vec!["run.gif"]);
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    assert_eq!(decode(&path), vec![(320, 240, 12); 4]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn no_frames_give_an_empty_animation_and_bad_extensions_an_error() {
    let region = region_with_hole();
    let dir = scratch("animation-edge");
    let style = Style {
        width: 64,
        height: 64,
    };
    animation(&dir.join("empty.gif"), "", &region, &[], 100, &style).unwrap();
    assert!(decode(&dir.join("empty.gif")).is_empty());
    let err = animation(&dir.join("run.png"), "", &region, &[], 100, &style).unwrap_err();
    assert!(
        matches!(
            err,
            PlotError::UnsupportedFormat {
                expected: ".gif",
                ..
            }
        ),
        "{err}"
    );
    let huge = Style {
        width: 8192,
        height: 70_000,
    };
    let err = animation(&dir.join("huge.gif"), "", &region, &[], 100, &huge).unwrap_err();
    assert!(matches!(err, PlotError::InvalidSize { .. }), "{err}");
    assert_eq!(listing(&dir), vec!["empty.gif"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
