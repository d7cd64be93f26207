//! Animated GIFs of a run: one partition picture per frame, with the paths travelled so far.

use std::borrow::Cow;
use std::io::{BufWriter, Write};
use std::path::Path;

use gvcover_control::Swarm;
use gvcover_geometry::{Coord, Region};
use gvcover_partition::Evaluation;

use crate::clip::Pt;
use crate::output::{extension, render_rgb, write_atomically};
use crate::palette::GifPalette;
use crate::partition::{Scene, marks, window};
use crate::{PlotError, Style, font};

/// Writes `frames` as an animated GIF that loops forever: frame `k` is the partition picture of
/// `frames[k]` (as by [`partition_figure`](crate::partition_figure)) titled `title (k+1/n)`, with
/// every agent's path over frames `0..=k`. All frames share one view, which holds the region and
/// every agent position of the run. Frames are shown `delay_ms` milliseconds each, rounded to the
/// GIF's unit of 10 ms. Colours are mapped to one fixed palette (exact for the figure's own
/// colours), which is fast and keeps colours stable from frame to frame.
///
/// `path` must end in `.gif`. An empty `frames` gives a valid GIF with no frame.
pub fn animation(
    path: &Path,
    title: &str,
    region: &Region,
    frames: &[(Swarm, Evaluation)],
    delay_ms: u16,
    style: &Style,
) -> Result<(), PlotError> {
    if extension(path).as_deref() != Some("gif") {
        return Err(PlotError::UnsupportedFormat {
            path: path.to_path_buf(),
            expected: ".gif",
        });
    }
    let (w, h) = style.checked()?;
    let (gw, gh) = (u16::try_from(w), u16::try_from(h));
    let (Ok(gw), Ok(gh)) = (gw, gh) else {
        return Err(PlotError::InvalidSize {
            width: w,
            height: h,
            max: u32::from(u16::MAX),
        });
    };
    font::ensure_registered()?;
    let palette = GifPalette::get();
    let all_positions: Vec<Pt> = frames
        .iter()
        .flat_map(|(swarm, _)| marks(swarm).into_iter().map(|m| m.q))
        .collect();
    let view = window(region, all_positions);
    let delay_cs = delay_ms.saturating_add(5) / 10;
    let gif_error = |source| PlotError::Gif {
        path: path.to_path_buf(),
        source,
    };
    write_atomically(path, |tmp| {
        let io = |source| PlotError::Io {
            path: tmp.to_path_buf(),
            source,
        };
        let file = std::fs::File::create(tmp).map_err(io)?;
        let mut encoder =
            gif::Encoder::new(BufWriter::new(file), gw, gh, &palette.rgb).map_err(gif_error)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(gif_error)?;
        let mut paths: Vec<Vec<Coord<f64>>> = Vec::new();
        let n = frames.len();
        for (k, (swarm, evaluation)) in frames.iter().enumerate() {
            for (i, m) in marks(swarm).iter().enumerate() {
                if paths.len() <= i {
                    paths.resize_with(i + 1, Vec::new);
                }
                paths[i].push(Coord { x: m.q.0, y: m.q.1 });
            }
            let mut scene = Scene::new(
                &format!("{title} ({}/{n})", k + 1),
                region,
                swarm,
                evaluation,
                Some(&paths),
            );
            scene.window = view;
            let rgb = render_rgb(&scene, (w, h)).map_err(|e| PlotError::Draw {
                path: path.to_path_buf(),
                message: e.0,
            })?;
            let frame = gif::Frame {
                width: gw,
                height: gh,
                delay: delay_cs,
                buffer: Cow::Owned(palette.indices(&rgb)),
                ..gif::Frame::default()
            };
            encoder.write_frame(&frame).map_err(gif_error)?;
        }
        let mut out = encoder.into_inner().map_err(gif_error)?;
        out.flush().map_err(io)?;
        Ok(())
    })
}
