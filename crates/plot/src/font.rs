//! The embedded font: DejaVu Sans, registered with plotters so that no system font library
//! (fontconfig, freetype) is needed.
//!
//! The font file and its licence are in `assets/` (`DejaVuSans.ttf`, `LICENSE-DejaVu.txt`).

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use crate::PlotError;

/// The family name under which the embedded font is registered; every text in every figure uses
/// it. SVG files carry it as their `font-family`, a CSS list, so viewers without DejaVu Sans fall
/// back to their own sans-serif font.
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

/// DejaVu Sans 2.37 (Bitstream Vera licence, see `assets/LICENSE-DejaVu.txt`).
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the embedded font once per process; later calls return the first call's outcome.
pub(crate) fn ensure_registered() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Text in the embedded font, `size_px` pixels high, in black.
pub(crate) fn text(size_px: f64) -> plotters::style::TextStyle<'static> {
    plotters::style::TextStyle::from(plotters::style::FontDesc::new(
        plotters::style::FontFamily::Name(FAMILY),
        size_px,
        FontStyle::Normal,
    ))
    .color(&crate::palette::INK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_registers_and_lays_out_text() {
        ensure_registered().unwrap();
        let font = plotters::style::FontDesc::new(
            plotters::style::FontFamily::Name(FAMILY),
            20.0,
            FontStyle::Normal,
        );
        let (w, h) = font.box_size("x [m]").unwrap();
        assert!(w > 20 && h > 5, "{w} x {h}");
    }
}
