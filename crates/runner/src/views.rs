//! What a run shows beyond its data files: `replay.html` ([`crate::replay`]) and `figures/`
//! ([`crate::figures`]), made from the run directory after `gvcover run`, or later by `gvcover
//! replay` and `gvcover plot`. The run is read once and its first and last steps evaluated once
//! for both.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::figures::{FigureError, write_figures};
use crate::replay::{Ends, ReplayError, ReplayInfo, replay_html, write_page};
use crate::rundir::RunData;

/// Why the replay or the figures could not be made.
#[derive(Debug, Error)]
pub enum ViewsError {
    /// The replay failed (or the run directory cannot be read).
    #[error(transparent)]
    Replay(#[from] ReplayError),
    /// A figure failed.
    #[error(transparent)]
    Figures(#[from] FigureError),
}

impl ViewsError {
    /// Whether the error is the user's (a directory that is not a run): exit code 2.
    pub fn is_input(&self) -> bool {
        matches!(self, ViewsError::Replay(ReplayError::RunDir(_)))
    }
}

/// What [`write_views`] wrote.
#[derive(Debug, Clone, Default)]
pub struct Views {
    /// The replay, if one was asked for.
    pub replay: Option<ReplayInfo>,
    /// The figures written.
    pub figures: Vec<PathBuf>,
}

/// Reads the run in `dir` and writes its replay to `replay` and its figures into `figures`
/// (either may be `None`).
pub fn write_views(
    dir: &Path,
    replay: Option<&Path>,
    figures: Option<&Path>,
) -> Result<Views, ViewsError> {
    let run = RunData::read(dir).map_err(ReplayError::from)?;
    let ends = Ends::of(&run)?;
    let mut views = Views::default();
    if let Some(out) = replay {
        let (html, info) = replay_html(&run, &ends)?;
        write_page(out, &html)?;
        views.replay = Some(info);
    }
    if let Some(fig_dir) = figures {
        views.figures = write_figures(&run, &ends, fig_dir)?;
    }
    Ok(views)
}
