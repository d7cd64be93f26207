//! The colours of every figure: one fixed, colour-blind-friendly cycle of twelve agent colours
//! (Okabe & Ito, "Color Universal Design", 2008, without its black, then five of Paul Tol's
//! "muted" scheme), light tints of it for cells, marker shapes for swarms larger than the cycle,
//! and the few neutral colours.
//!
//! Agent `i` gets [`agent`]`(i)` for its lines and marker, [`agent_fill`]`(i)` for its cell and
//! [`marker`]`(i)` for its marker's shape. Up to [`AGENT_COLOURS`]`.len()` agents the colours
//! alone tell them apart; beyond, agents `i` and `i + 12` share a colour but not a marker shape
//! (circle, square, triangle, diamond, cross in turn), and every marker carries its index label.

use plotters::style::RGBColor;

/// The agent colours, in cycle order: blue, orange, bluish green, vermillion, sky blue, reddish
/// purple, yellow (Okabe & Ito), then indigo, wine, green, olive and brown (Tol).
pub const AGENT_COLOURS: [RGBColor; 12] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0xF0, 0xE4, 0x42),
    RGBColor(0x33, 0x22, 0x88),
    RGBColor(0x88, 0x22, 0x55),
    RGBColor(0x11, 0x77, 0x33),
    RGBColor(0x99, 0x99, 0x33),
    RGBColor(0x66, 0x11, 0x00),
];

/// The shape of an agent's marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A filled circle (the first [`AGENT_COLOURS`]`.len()` agents).
    Circle,
    /// A filled square.
    Square,
    /// A filled triangle, point up.
    Triangle,
    /// A filled diamond.
    Diamond,
    /// A filled plus-shaped cross.
    Cross,
}

impl Marker {
    /// The shape's name in lower case (`circle`, `square`, ...), as the replay page reads it.
    pub fn name(self) -> &'static str {
        match self {
            Marker::Circle => "circle",
            Marker::Square => "square",
            Marker::Triangle => "triangle",
            Marker::Diamond => "diamond",
            Marker::Cross => "cross",
        }
    }
}

/// The marker shapes, in the order successive rounds of the colour cycle take them.
pub const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::Cross,
];

/// The marker shape of agent `i`: one shape per round of the colour cycle.
///
/// ```
/// use gvcover_plot::palette::{Marker, marker, agent};
/// assert_eq!(marker(0), Marker::Circle);
/// assert_eq!(marker(12), Marker::Square);
/// assert_eq!(agent(0), agent(12));
/// // Agents sharing a colour never share a shape within 60 agents.
/// assert_ne!((agent(3), marker(3)), (agent(15), marker(15)));
/// ```
pub fn marker(i: usize) -> Marker {
    MARKERS[(i / AGENT_COLOURS.len()) % MARKERS.len()]
}

/// How much of the agent colour a cell fill keeps (the rest is white).
const FILL_STRENGTH: f64 = 0.4;

/// The colour of agent `i`'s lines, marker and path.
pub fn agent(i: usize) -> RGBColor {
    AGENT_COLOURS[i % AGENT_COLOURS.len()]
}

/// The light tint that fills agent `i`'s cell: [`agent`]`(i)` mixed with white.
///
/// ```
/// use gvcover_plot::palette::{agent_fill, agent};
/// assert_ne!(agent_fill(0), agent(0));
/// assert_eq!(agent_fill(0), agent_fill(12));
/// ```
pub fn agent_fill(i: usize) -> RGBColor {
    tint(agent(i), FILL_STRENGTH)
}

/// `c` mixed with white, keeping the fraction `strength` of `c`.
pub(crate) fn tint(c: RGBColor, strength: f64) -> RGBColor {
    let mix = |v: u8| (strength * f64::from(v) + (1.0 - strength) * 255.0).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// The background of the picture.
pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
/// Inside the region but in no cell: the neutral zone (white, as in the paper's figures).
pub const NEUTRAL: RGBColor = RGBColor(255, 255, 255);
/// Outside the region, holes included, inside the plotting area.
pub const OUTSIDE: RGBColor = RGBColor(0xD9, 0xD9, 0xD9);
/// Fill of tie regions (under a hatching in the tied agents' colours).
pub const TIE_FILL: RGBColor = RGBColor(0xF2, 0xF2, 0xF2);
/// Region outline, text and axes.
pub const INK: RGBColor = RGBColor(0, 0, 0);
/// Thin outlines of cells.
pub const CELL_EDGE: RGBColor = RGBColor(0x70, 0x70, 0x70);

/// Every colour a figure paints unmixed, for the fixed GIF palette.
pub(crate) fn named_colours() -> Vec<RGBColor> {
    let mut v = vec![BACKGROUND, NEUTRAL, OUTSIDE, TIE_FILL, INK, CELL_EDGE];
    for i in 0..AGENT_COLOURS.len() {
        v.push(agent(i));
        v.push(agent_fill(i));
    }
    v
}

/// The fixed 256-colour palette of animated GIFs and a lookup table from 15-bit RGB to it.
///
/// The palette holds every [`named_colours`] entry exactly, a 6 × 6 × 6 colour cube and a ramp of
/// greys (for anti-aliased text and lines); the table maps each 5-bit-per-channel bin to the
/// nearest palette entry, and the bin of each named colour to that colour.
pub(crate) struct GifPalette {
    /// `r, g, b` triples, 256 of them.
    pub(crate) rgb: Vec<u8>,
    lut: Vec<u8>,
}

impl GifPalette {
    /// The palette, built once per process.
    pub(crate) fn get() -> &'static Self {
        static PALETTE: std::sync::OnceLock<GifPalette> = std::sync::OnceLock::new();
        PALETTE.get_or_init(Self::build)
    }

    fn build() -> Self {
        let mut colours: Vec<(u8, u8, u8)> =
            named_colours().iter().map(|c| (c.0, c.1, c.2)).collect();
        let named = colours.len();
        for r in 0..6u8 {
            for g in 0..6u8 {
                for b in 0..6u8 {
                    colours.push((51 * r, 51 * g, 51 * b));
                }
            }
        }
        let mut grey = 10u8;
        while colours.len() < 256 {
            colours.push((grey, grey, grey));
            grey = grey.saturating_add(12);
        }
        colours.truncate(256);
        let bin = |r: u8, g: u8, b: u8| {
            (usize::from(r >> 3) << 10) | (usize::from(g >> 3) << 5) | usize::from(b >> 3)
        };
        let mut lut = vec![0u8; 1 << 15];
        for (k, slot) in lut.iter_mut().enumerate() {
            let centre = |v: usize| ((v & 31) << 3) as i32 + 4;
            let (r, g, b) = (centre(k >> 10), centre(k >> 5), centre(k));
            let mut best = (i32::MAX, 0usize);
            for (j, c) in colours.iter().enumerate() {
                let d = (r - i32::from(c.0)).pow(2)
                    + (g - i32::from(c.1)).pow(2)
                    + (b - i32::from(c.2)).pow(2);
                if d < best.0 {
                    best = (d, j);
                }
            }
            *slot = best.1 as u8;
        }
        for (j, c) in colours.iter().take(named).enumerate() {
            lut[bin(c.0, c.1, c.2)] = j as u8;
        }
        let rgb = colours.iter().flat_map(|c| [c.0, c.1, c.2]).collect();
        Self { rgb, lut }
    }

    /// Palette indices of an RGB buffer (three bytes per pixel).
    pub(crate) fn indices(&self, rgb: &[u8]) -> Vec<u8> {
        rgb.chunks_exact(3)
            .map(|p| {
                let k = (usize::from(p[0] >> 3) << 10)
                    | (usize::from(p[1] >> 3) << 5)
                    | usize::from(p[2] >> 3);
                self.lut[k]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gif_palette_keeps_every_named_colour_exactly() {
        let p = GifPalette::get();
        assert_eq!(p.rgb.len(), 3 * 256);
        for c in named_colours() {
            let i = usize::from(p.indices(&[c.0, c.1, c.2])[0]);
            assert_eq!(&p.rgb[3 * i..3 * i + 3], &[c.0, c.1, c.2], "{c:?}");
        }
        // Any other colour maps to a palette entry within the cube's half spacing per channel.
        let i = usize::from(p.indices(&[100, 200, 30])[0]);
        let got = &p.rgb[3 * i..3 * i + 3];
        assert!(
            got.iter()
                .zip([100u8, 200, 30])
                .all(|(&a, b)| a.abs_diff(b) <= 30),
            "{got:?}"
        );
    }

    #[test]
    fn fills_are_distinct_from_each_other_and_from_the_neutral_colours() {
        let mut all: Vec<RGBColor> = (0..AGENT_COLOURS.len()).map(agent_fill).collect();
        all.extend([NEUTRAL, OUTSIDE, TIE_FILL]);
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                let d = i32::from(a.0).abs_diff(i32::from(b.0))
                    + i32::from(a.1).abs_diff(i32::from(b.1))
                    + i32::from(a.2).abs_diff(i32::from(b.2));
                assert!(d >= 20, "{a:?} and {b:?} are too close ({d})");
            }
        }
    }
}
