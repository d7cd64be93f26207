//! Limited communication in runs: the `[communication]` table of a scenario (issue 17, part 4).
//!
//! ```toml
//! [communication]
//! range_m = 1.5      # metres, horizontal distance between nominal positions
//! ```
//!
//! Each agent builds its own cell from the agents within `range_m` of it and moves along its own
//! gradient there (`gvcover_control::LocalLaw`); `H` and the coverage are still evaluated on the
//! global partition. `timeseries.csv` gains `H_local` (the sum of the agents' local objectives,
//! `gvcover_control::LocalViews::h_local`) and `summary.json` gives the final `H_local`.
//!
//! Validation rejects a missing, negative or non-finite `range_m`, unknown keys, and the table
//! without `[control]`.

use serde::Deserialize;
use toml::Spanned;

use crate::ControlSpec;
use crate::format::Num;
use crate::problem::{Problem, Source};

/// `[communication]` as written in the file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCommunication {
    pub(crate) range_m: Option<Num>,
}

/// A validated `[communication]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommunicationSpec {
    /// The range, metres: finite and non-negative.
    pub range_m: f64,
}

/// Validates `[communication]`, reporting every problem to `problems`; `Some(None)` without the
/// table, `None` when it is invalid.
pub(crate) fn check(
    table: Option<&Spanned<RawCommunication>>,
    control: Option<&ControlSpec>,
    source: &Source<'_>,
    problems: &mut Vec<Problem>,
) -> Option<Option<CommunicationSpec>> {
    let Some(table) = table else {
        return Some(None);
    };
    if control.is_none() {
        problems.push(source.problem(
            "communication",
            Some(table.span()),
            None,
            "limited communication applies to runs: add a [control] table",
        ));
        return None;
    }
    match &table.get_ref().range_m {
        None => {
            problems.push(source.problem(
                "communication.range_m",
                Some(table.span()),
                None,
                "is required: the communication range in metres, e.g. range_m = 1.5",
            ));
            None
        }
        Some(r) => {
            let v = *r.get_ref();
            if v.is_finite() && v >= 0.0 {
                Some(Some(CommunicationSpec { range_m: v }))
            } else {
                problems.push(source.problem(
                    "communication.range_m",
                    Some(r.span()),
                    Some(format!("{v}")),
                    "must be a finite number of metres, at least 0",
                ));
                None
            }
        }
    }
}
