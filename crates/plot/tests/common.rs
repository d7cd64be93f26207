//! Fixtures: small regions, swarms and evaluations, a scratch directory, and readers of the
//! written files.

use std::path::{Path, PathBuf};

use gvcover_control::Swarm;
use gvcover_geometry::{Coord, Density, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, Evaluation, PtzAgent, evaluate_disk, evaluate_ptz};
use gvcover_sensing::{
    DiskAgent, ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, Uncertainty,
};

pub fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

/// A 6 m square with a 1 m square hole near its top-right corner.
pub fn region_with_hole() -> Region {
    Region::new(
        vec![c(0.0, 0.0), c(6.0, 0.0), c(6.0, 6.0), c(0.0, 6.0)],
        vec![vec![c(4.5, 4.5), c(5.5, 4.5), c(5.5, 5.5), c(4.5, 5.5)]],
    )
    .unwrap()
}

pub fn camera() -> PtzCamera {
    PtzCamera {
        limits: PtzLimits {
            z_min_m: 0.3,
            z_max_m: 2.3,
            tilt_max_rad: 30f64.to_radians(),
            half_fov_min_rad: 15f64.to_radians(),
            half_fov_max_rad: 35f64.to_radians(),
        },
        footprint: FootprintModel::Paper,
        erosion: ErosionMode::Paper,
    }
}

pub fn ptz_agent(x: f64, y: f64, z: f64, tilt_deg: f64, r: f64) -> PtzAgent {
    PtzAgent {
        pose: PtzPose {
            q: c(x, y),
            z_m: z,
            pan_rad: 0.3,
            tilt_rad: tilt_deg.to_radians(),
            half_fov_rad: 25f64.to_radians(),
        },
        uncertainty: Uncertainty {
            horizontal_m: r,
            vertical_m: 0.05,
        },
    }
}

/// Agents 0 and 1 overlap with equal quality (a tie); agent 2 is well inside; agent 3 is
/// outside the region; agent 4 has an empty guaranteed footprint (its uncertainty is larger than
/// its footprint).
pub fn ptz_swarm() -> Swarm {
    Swarm::Ptz {
        camera: camera(),
        agents: vec![
            ptz_agent(1.5, 1.5, 1.5, 0.0, 0.05),
            ptz_agent(2.3, 1.7, 1.5, 0.0, 0.05),
            ptz_agent(3.5, 4.0, 2.0, 10.0, 0.1),
            ptz_agent(9.0, 3.0, 1.0, 0.0, 0.05),
            ptz_agent(1.2, 4.5, 0.5, 0.0, 0.5),
        ],
    }
}

pub fn evaluate(region: &Region, swarm: &Swarm) -> Evaluation {
    let tol = Tolerance::for_extent(region.extent());
    match swarm {
        Swarm::Ptz { camera, agents } => {
            evaluate_ptz(region, &Density::Uniform, camera, agents, &tol).unwrap()
        }
        Swarm::Disk { partition, agents } => {
            evaluate_disk(region, &Density::Uniform, agents, *partition, &tol).unwrap()
        }
    }
}

pub fn disk_swarm(kind: DiskPartitionKind) -> Swarm {
    let agents = [(1.0, 1.0), (4.0, 1.5), (2.0, 4.0), (4.8, 3.5)]
        .iter()
        .map(|&(x, y)| DiskAgent {
            q: c(x, y),
            radius_m: 1.2,
            uncertainty_m: 0.3,
        })
        .collect();
    Swarm::Disk {
        partition: kind,
        agents,
    }
}

/// A fresh, empty directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gvcover-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names of the files in `dir`, sorted.
pub fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A decoded PNG: width, height and RGB(A) pixels.
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub channels: usize,
    pub pixels: Vec<u8>,
}

impl Picture {
    pub fn read(path: &Path) -> Self {
        let bytes = std::fs::read(path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut pixels = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut pixels).unwrap();
        pixels.truncate(info.buffer_size());
        Self {
            width: info.width,
            height: info.height,
            channels: info.color_type.samples(),
            pixels,
        }
    }

    pub fn rgb(&self, x: u32, y: u32) -> (u8, u8, u8) {
        let k = self.channels * (y as usize * self.width as usize + x as usize);
        (self.pixels[k], self.pixels[k + 1], self.pixels[k + 2])
    }
}

/// `#rrggbb` of a colour, as plotters writes it in SVG.
pub fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// The number of `<polygon>` elements of an SVG filled with `colour`.
pub fn polygons_filled(svg: &str, colour: plotters::style::RGBColor) -> usize {
    let fill = format!("fill=\"{}\"", hex(colour));
    svg.split("<polygon")
        .skip(1)
        .filter(|element| {
            element
                .split('>')
                .next()
                .is_some_and(|attrs| attrs.contains(&fill))
        })
        .count()
}

/// Writes `name.svg` and `name.png` in a fresh directory with `write`, checks that exactly those
/// two non-empty files exist (no temporary file left), and returns the SVG text and the decoded
/// PNG.
pub fn both_formats(
    test: &str,
    style: &gvcover_plot::Style,
    write: impl Fn(&Path) -> Result<(), gvcover_plot::PlotError>,
) -> (String, Picture) {
    let dir = scratch(test);
    let (svg, png) = (dir.join("figure.svg"), dir.join("figure.png"));
    write(&svg).unwrap();
    write(&png).unwrap();
    assert_eq!(listing(&dir), vec!["figure.png", "figure.svg"]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
        "{}",
        &text[..60.min(text.len())]
    );
    let picture = Picture::read(&png);
    assert_eq!((picture.width, picture.height), (style.width, style.height));
    std::fs::remove_dir_all(&dir).unwrap();
    (text, picture)
}

/// How many pixels of `picture` have exactly `colour`.
pub fn count_pixels(picture: &Picture, colour: plotters::style::RGBColor) -> usize {
    picture
        .pixels
        .chunks_exact(picture.channels)
        .filter(|p| (p[0], p[1], p[2]) == (colour.0, colour.1, colour.2))
        .count()
}

/// The contents of the SVG's `<text>` elements, trimmed.
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1;
            Some(body.split("</text>").next()?.trim().to_owned())
        })
        .collect()
}

/// Whether the SVG has a `<text>` element reading exactly `s`.
pub fn has_text(svg: &str, s: &str) -> bool {
    texts(svg).iter().any(|t| t == s)
}
