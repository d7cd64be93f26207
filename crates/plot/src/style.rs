//! The size of a figure.

use crate::PlotError;

/// Picture size in pixels. SVG figures use the same numbers as their user-unit size.
///
/// ```
/// let style = gvcover_plot::Style::default();
/// assert_eq!((style.width, style.height), (800, 800));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Style {
    /// Width, pixels (16 to [`Style::MAX_SIDE`]).
    pub width: u32,
    /// Height, pixels (16 to [`Style::MAX_SIDE`]).
    pub height: u32,
}

impl Style {
    /// The largest side accepted, pixels.
    pub const MAX_SIDE: u32 = 8192;
    /// The smallest side accepted, pixels.
    pub const MIN_SIDE: u32 = 16;

    /// The size as a pair, after checking it is in range.
    pub(crate) fn checked(&self) -> Result<(u32, u32), PlotError> {
        let ok = |s: u32| (Self::MIN_SIDE..=Self::MAX_SIDE).contains(&s);
        if ok(self.width) && ok(self.height) {
            Ok((self.width, self.height))
        } else {
            Err(PlotError::InvalidSize {
                width: self.width,
                height: self.height,
                max: Self::MAX_SIDE,
            })
        }
    }
}

impl Default for Style {
    /// 800 × 800 pixels.
    fn default() -> Self {
        Self {
            width: 800,
            height: 800,
        }
    }
}
