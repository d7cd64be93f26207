//! Writing a figure: the format from the path's extension, rendering, and an atomic write (a
//! temporary file in the target directory, renamed into place when complete).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use plotters::backend::{BitMapBackend, DrawingBackend, RGBPixel, SVGBackend};
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, IntoDrawingArea};

use crate::fill::FillBackend;
use crate::{PlotError, Style, font};

/// A drawing failure inside a figure, before the path it concerns is known.
#[derive(Debug)]
pub(crate) struct DrawError(pub(crate) String);

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for DrawError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        Self(e.to_string())
    }
}

impl<E: std::error::Error + Send + Sync> From<plotters_backend::DrawingErrorKind<E>> for DrawError {
    fn from(e: plotters_backend::DrawingErrorKind<E>) -> Self {
        Self(e.to_string())
    }
}

/// Something that draws itself on a drawing area of either backend.
pub(crate) trait Figure {
    /// Draws the whole picture on `root`.
    fn draw<DB: FillBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>;
}

/// The still-image formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Svg,
    Png,
}

/// The lower-cased extension of `path`, if any.
pub(crate) fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

impl Format {
    /// The format named by the path's extension.
    pub(crate) fn of(path: &Path) -> Result<Self, PlotError> {
        match extension(path).as_deref() {
            Some("svg") => Ok(Self::Svg),
            Some("png") => Ok(Self::Png),
            _ => Err(PlotError::UnsupportedFormat {
                path: path.to_path_buf(),
                expected: ".svg or .png",
            }),
        }
    }
}

/// Renders `figure` into an RGB buffer of `size` pixels (three bytes per pixel, row-major).
pub(crate) fn render_rgb(figure: &impl Figure, size: (u32, u32)) -> Result<Vec<u8>, DrawError> {
    let mut buffer = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    {
        let backend = BitMapBackend::<RGBPixel>::with_buffer_and_format(&mut buffer, size)
            .map_err(|e| DrawError(e.to_string()))?;
        let root = backend.into_drawing_area();
        figure.draw(&root)?;
        root.present()?;
    }
    Ok(buffer)
}

/// Renders `figure` as an SVG document of `size` pixels.
pub(crate) fn render_svg(figure: &impl Figure, size: (u32, u32)) -> Result<String, DrawError> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        figure.draw(&root)?;
        root.present()?;
    }
    Ok(text)
}

/// Writes `figure` to `path` as SVG or PNG, by the path's extension.
pub(crate) fn save(path: &Path, style: &Style, figure: &impl Figure) -> Result<(), PlotError> {
    let format = Format::of(path)?;
    let size = style.checked()?;
    font::ensure_registered()?;
    let draw = |e: DrawError| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.0,
    };
    match format {
        Format::Svg => {
            let text = render_svg(figure, size).map_err(draw)?;
            write_atomically(path, |tmp| {
                std::fs::write(tmp, text.as_bytes()).map_err(|source| PlotError::Io {
                    path: tmp.to_path_buf(),
                    source,
                })
            })
        }
        Format::Png => {
            let rgb = render_rgb(figure, size).map_err(draw)?;
            write_atomically(path, |tmp| write_png(tmp, &rgb, size).map_err(draw))
        }
    }
}

/// Encodes an RGB buffer as PNG at `tmp` (whose extension must be `.png`).
fn write_png(tmp: &Path, rgb: &[u8], size: (u32, u32)) -> Result<(), DrawError> {
    let mut backend = BitMapBackend::<RGBPixel>::new(tmp, size);
    backend.blit_bitmap((0, 0), size, rgb)?;
    backend.present()?;
    Ok(())
}

/// Calls `write` with a fresh temporary path next to `path` (same extension), then renames it to
/// `path`; on failure the temporary file is removed.
pub(crate) fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let tmp = temporary_path(path);
    let result = write(&tmp).and_then(|()| {
        std::fs::rename(&tmp, path).map_err(|source| PlotError::Io {
            path: path.to_path_buf(),
            source,
        })
    });
    if result.is_err() {
        // Nothing more can be done if this fails too; the first error is the one to report.
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `dir/.name.<pid>-<n>.tmp.<ext>`: hidden, unique within the process, and with the target's
/// extension (the PNG encoder picks its format from it).
fn temporary_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure".to_owned());
    let ext = extension(path).unwrap_or_default();
    let tmp = format!(".{name}.{}-{n}.tmp.{ext}", std::process::id());
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.join(tmp),
        _ => PathBuf::from(tmp),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_path_is_hidden_next_to_the_target_with_its_extension() {
        let t = temporary_path(Path::new("out/fig.PNG"));
        assert_eq!(t.parent(), Some(Path::new("out")));
        let name = t.file_name().unwrap().to_str().unwrap();
        assert!(
            name.starts_with(".fig.PNG.") && name.ends_with(".tmp.png"),
            "{name}"
        );
        assert_ne!(
            temporary_path(Path::new("fig.svg")),
            temporary_path(Path::new("fig.svg"))
        );
    }

    #[test]
    fn format_follows_the_extension_case_insensitively() {
        assert_eq!(Format::of(Path::new("a.SVG")).unwrap(), Format::Svg);
        assert_eq!(Format::of(Path::new("a.png")).unwrap(), Format::Png);
        assert!(matches!(
            Format::of(Path::new("a.pdf")),
            Err(PlotError::UnsupportedFormat { .. })
        ));
        assert!(Format::of(Path::new("noext")).is_err());
    }
}
