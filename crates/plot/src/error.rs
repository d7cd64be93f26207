//! The one error type of the crate.

use std::path::PathBuf;

use thiserror::Error;

/// Why a figure could not be written. No variant leaves a partial file behind: figures are written
/// to a temporary name in the target directory and renamed into place only when complete.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The path's extension names no format this function writes. Remedy: end the path in one of
    /// the extensions listed in `expected` (case does not matter).
    #[error("{}: unsupported figure format, expected a path ending in {expected}", path.display())]
    UnsupportedFormat {
        /// The path asked for.
        path: PathBuf,
        /// The extensions accepted, e.g. `.svg or .png`.
        expected: &'static str,
    },
    /// The requested picture size is unusable. Remedy: give a width and height between 16 and
    /// `max` pixels.
    #[error("figure size {width}x{height} px is out of range: each side must be 16 to {max} px")]
    InvalidSize {
        /// Requested width, pixels.
        width: u32,
        /// Requested height, pixels.
        height: u32,
        /// The largest side accepted.
        max: u32,
    },
    /// The drawing library reported a failure while drawing. Remedy: none expected; this is a bug
    /// to report with the figure's inputs.
    #[error("{}: drawing failed: {message}", path.display())]
    Draw {
        /// The figure being drawn.
        path: PathBuf,
        /// The drawing library's message.
        message: String,
    },
    /// Writing, renaming or removing a file failed. Remedy: check that the directory exists and
    /// is writable.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file concerned (the temporary file, or the target).
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// Encoding the animated GIF failed. Remedy: as for [`PlotError::Io`]; the encoder fails
    /// mostly when writing fails.
    #[error("{}: GIF encoding failed: {source}", path.display())]
    Gif {
        /// The animation being written.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: gif::EncodingError,
    },
    /// The embedded font could not be registered with the drawing library. Remedy: none; the font
    /// is compiled into the crate, so this is a bug.
    #[error("the embedded font could not be registered")]
    Font,
}
