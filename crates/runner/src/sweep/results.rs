//! The rows of `results.jsonl` and `results.csv`, and reading them back after a kill.
//!
//! `results.jsonl` is appended one line per finished run, each line flushed and synced before the
//! next run is reported. A sweep killed at any moment leaves at most one incomplete line, at the
//! end; [`read_rows`] drops it (and truncates the file to its last complete line), so that the
//! run is made again.

use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value as Json};

use super::SweepError;
use crate::RunSummary;

/// One run of a sweep: its id, parameters and seed, the summary figures of its run (those of
/// `summary.json` but the agents' final states and the vehicle block), or its error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The stable id of the run.
    pub run_id: String,
    /// Field → value, as the axes set them.
    pub params: Map<String, Json>,
    /// The ensemble seed, or null.
    pub seed: Option<u64>,
    /// The scenario's name.
    pub scenario: Option<String>,
    /// The control law.
    pub law: Option<String>,
    /// Steps taken.
    pub steps: Option<u64>,
    /// Steps planned.
    pub steps_planned: Option<u64>,
    /// Simulated time reached, seconds.
    pub t_s: Option<f64>,
    /// Final `H`.
    #[serde(rename = "H")]
    pub h: Option<f64>,
    /// `H` at the start.
    #[serde(rename = "H_initial")]
    pub h_initial: Option<f64>,
    /// Final coverage, in `[0, 1]`.
    pub coverage: Option<f64>,
    /// Final quality ratio, in `[0, 1]`.
    pub quality_ratio: Option<f64>,
    /// Steps after which `H` fell.
    pub steps_h_fell: Option<u64>,
    /// The largest fall of `H` over one step.
    pub largest_h_fall: Option<f64>,
    /// Step halvings of monotone mode.
    pub halvings: Option<u64>,
    /// Whether the run was stopped early.
    pub interrupted: Option<bool>,
    /// Why the run failed, or null.
    pub error: Option<String>,
    /// Wall time of the run, seconds (the one field that differs between identical sweeps).
    pub wall_time_s: f64,
}

impl Row {
    /// The row of a finished run.
    pub fn finished(
        run_id: String,
        params: Map<String, Json>,
        seed: Option<u64>,
        s: &RunSummary,
    ) -> Self {
        Row {
            run_id,
            params,
            seed,
            scenario: Some(s.scenario.clone()),
            law: Some(s.law.to_owned()),
            steps: Some(s.steps),
            steps_planned: Some(s.steps_planned),
            t_s: Some(s.t_s),
            h: Some(s.h),
            h_initial: Some(s.h_initial),
            coverage: Some(s.coverage),
            quality_ratio: Some(s.quality_ratio),
            steps_h_fell: Some(s.steps_h_fell),
            largest_h_fall: Some(s.largest_h_fall),
            halvings: Some(s.halvings),
            interrupted: Some(s.interrupted),
            error: None,
            wall_time_s: s.wall_time_s,
        }
    }

    /// The row of a run that failed.
    pub fn failed(
        run_id: String,
        params: Map<String, Json>,
        seed: Option<u64>,
        error: String,
        wall_time_s: f64,
    ) -> Self {
        Row {
            run_id,
            params,
            seed,
            scenario: None,
            law: None,
            steps: None,
            steps_planned: None,
            t_s: None,
            h: None,
            h_initial: None,
            coverage: None,
            quality_ratio: None,
            steps_h_fell: None,
            largest_h_fall: None,
            halvings: None,
            interrupted: None,
            error: Some(error),
            wall_time_s,
        }
    }

    /// The row without its wall time, for comparing two sweeps.
    pub fn timeless(&self) -> Row {
        Row {
            wall_time_s: 0.0,
            ..self.clone()
        }
    }
}

/// The columns of `results.csv` after `run_id`, `seed` and the parameter fields.
pub const CSV_COLUMNS: [&str; 15] = [
    "scenario",
    "law",
    "steps",
    "steps_planned",
    "t_s",
    "H",
    "H_initial",
    "coverage",
    "quality_ratio",
    "steps_h_fell",
    "largest_h_fall",
    "halvings",
    "interrupted",
    "wall_time_s",
    "error",
];

/// A CSV field, quoted when it must be.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

fn opt<T: ToString>(v: Option<&T>) -> String {
    v.map_or(String::new(), ToString::to_string)
}

/// `results.csv`: `run_id,seed,<fields…>,` then [`CSV_COLUMNS`], one line per row.
pub fn csv_table(fields: &[String], rows: &[Row]) -> String {
    let mut out = String::new();
    let mut header = vec!["run_id".to_owned(), "seed".to_owned()];
    header.extend(fields.iter().cloned());
    header.extend(CSV_COLUMNS.iter().map(|c| (*c).to_owned()));
    let header: Vec<String> = header.iter().map(|h| csv_field(h)).collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for r in rows {
        let mut cells = vec![r.run_id.clone(), opt(r.seed.as_ref())];
        for f in fields {
            cells.push(match r.params.get(f) {
                None | Some(Json::Null) => String::new(),
                Some(Json::String(s)) => s.clone(),
                Some(other) => other.to_string(),
            });
        }
        cells.extend([
            r.scenario.clone().unwrap_or_default(),
            r.law.clone().unwrap_or_default(),
            opt(r.steps.as_ref()),
            opt(r.steps_planned.as_ref()),
            opt(r.t_s.as_ref()),
            opt(r.h.as_ref()),
            opt(r.h_initial.as_ref()),
            opt(r.coverage.as_ref()),
            opt(r.quality_ratio.as_ref()),
            opt(r.steps_h_fell.as_ref()),
            opt(r.largest_h_fall.as_ref()),
            opt(r.halvings.as_ref()),
            opt(r.interrupted.as_ref()),
            r.wall_time_s.to_string(),
            r.error.clone().unwrap_or_default(),
        ]);
        let cells: Vec<String> = cells.iter().map(|c| csv_field(c)).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// One JSON line.
pub(crate) fn json_line(row: &Row) -> String {
    let mut s = serde_json::to_string(row).unwrap_or_default();
    s.push('\n');
    s
}

/// The rows of `path` (none if it does not exist). A last line that is incomplete (no newline, or
/// not a row) is cut off the file; an unreadable line before it is an error.
pub fn read_rows(path: &Path) -> Result<Vec<Row>, SweepError> {
    let io = |why: &str| {
        let why = why.to_owned();
        move |source| SweepError::Io {
            path: path.to_path_buf(),
            why,
            source,
        }
    };
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io("cannot read the results")(e)),
    };
    let mut rows = Vec::new();
    let mut good_end = 0usize;
    let mut start = 0usize;
    let mut repair = false;
    while start < bytes.len() {
        let Some(nl) = bytes[start..].iter().position(|b| *b == b'\n') else {
            // No newline: the last line was being written.
            repair = true;
            break;
        };
        let line = &bytes[start..start + nl];
        let next = start + nl + 1;
        match serde_json::from_slice::<Row>(line) {
            Ok(r) => {
                rows.push(r);
                good_end = next;
            }
            Err(_) if next == bytes.len() => {
                repair = true;
                break;
            }
            Err(e) => {
                return Err(SweepError::OtherSweep {
                    dir: path.to_path_buf(),
                    why: format!(
                        "line {} is not a result row ({e}); the file was not written by gvcover sweep",
                        rows.len() + 1
                    ),
                });
            }
        }
        start = next;
    }
    if repair {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io("cannot repair the last line"))?;
        f.set_len(good_end as u64)
            .and_then(|()| f.sync_all())
            .map_err(io("cannot repair the last line"))?;
    }
    Ok(rows)
}

/// Appends rows to `results.jsonl`, each flushed and synced.
pub(crate) struct Appender {
    file: std::fs::File,
    path: std::path::PathBuf,
}

impl Appender {
    pub(crate) fn open(path: &Path) -> Result<Self, SweepError> {
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|source| SweepError::Io {
                path: path.to_path_buf(),
                why: "cannot open the results for appending".into(),
                source,
            })?;
        Ok(Self {
            file,
            path: path.to_path_buf(),
        })
    }

    pub(crate) fn append(&mut self, row: &Row) -> Result<(), SweepError> {
        self.file
            .write_all(json_line(row).as_bytes())
            .and_then(|()| self.file.flush())
            .and_then(|()| self.file.sync_data())
            .map_err(|source| SweepError::Io {
                path: self.path.clone(),
                why: "cannot append a result".into(),
                source,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(id: &str) -> Row {
        Row::failed(id.into(), Map::new(), Some(1), "x, \"y\"".into(), 0.5)
    }

    #[test]
    fn half_written_last_line_is_cut_off() {
        let dir = crate::scratch::Scratch::new("rows");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("results.jsonl");
        let whole = format!("{}{}", json_line(&row("a")), json_line(&row("b")));
        for cut in [
            whole.len() - 1,
            whole.len() - 10,
            json_line(&row("a")).len() + 1,
        ] {
            std::fs::write(&path, &whole.as_bytes()[..cut]).unwrap();
            let rows = read_rows(&path).unwrap();
            assert_eq!(rows, vec![row("a")], "cut at {cut}");
            assert_eq!(
                std::fs::read_to_string(&path).unwrap(),
                json_line(&row("a"))
            );
        }
        std::fs::write(&path, &whole).unwrap();
        assert_eq!(read_rows(&path).unwrap().len(), 2);
        std::fs::write(&path, format!("garbage\n{whole}")).unwrap();
        assert!(read_rows(&path).is_err());
    }

    #[test]
    fn csv_quotes_fields_with_commas_and_quotes() {
        let text = csv_table(&[], &[row("a")]);
        let last = text.lines().nth(1).unwrap();
        assert!(last.starts_with("a,1,"), "{last}");
        assert!(last.ends_with(",0.5,\"x, \"\"y\"\"\""), "{last}");
    }
}
