//! Running a sweep: worker threads, each running one run at a time on a single-threaded pool, and
//! one writer that appends each finished run to `results.jsonl` (flushed and synced) before it
//! reports it. Started again on the same directory, a sweep skips the runs already recorded; at
//! the end `results.jsonl` and `results.csv` are rewritten in sweep order, atomically, so an
//! interrupted and resumed sweep ends with the same table as an uninterrupted one (apart from
//! `wall_time_s`).
//!
//! The output directory holds `sweep.json` (the sweep's id, name, shard, fields and the ids of
//! every run in sweep order), `results.jsonl`, `results.csv`, and with `keep_runs` each run's own
//! output directory under `runs/RUN_ID/`. Without it, runs write under `.work/` and are removed.

use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use toml::Value;

use super::error::chain;
use super::plan::{BuildError, build, params_json};
use super::results::{Appender, read_rows};
use super::{FieldPath, Row, RunSpec, Shard, Sweep, SweepError, csv_table, run_id};
use crate::output::write_file;
use crate::{RunOptions, run};

/// How to run a sweep.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExecuteOptions {
    /// The output directory (created if missing; a directory of the same sweep and shard is
    /// resumed).
    pub out_dir: PathBuf,
    /// Runs at a time (at least 1), each single-threaded.
    pub jobs: usize,
    /// The share of the runs to make.
    pub shard: Shard,
    /// Keep each run's output directory under `runs/RUN_ID/`.
    pub keep_runs: bool,
}

/// What a sweep, or a merge, ended with.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Every row of this shard (or merge), in sweep order.
    pub rows: Vec<Row>,
    /// Runs found already done in the directory and not made again.
    pub resumed: usize,
    /// Runs of the sweep with no row (a merge of incomplete shards), by id.
    pub missing: Vec<String>,
}

impl Outcome {
    /// The rows of runs that failed.
    pub fn failed(&self) -> Vec<&Row> {
        self.rows.iter().filter(|r| r.error.is_some()).collect()
    }
}

/// What the progress callback is told after each finished run.
#[derive(Debug)]
pub struct Progress<'a> {
    /// Runs of this shard done, including those resumed.
    pub done: usize,
    /// Runs of this shard.
    pub total: usize,
    /// Runs that failed so far (this session).
    pub failed: usize,
    /// The estimated time to the end, seconds, from this session's pace.
    pub eta_s: f64,
    /// The row just recorded.
    pub row: &'a Row,
}

/// `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Meta {
    format: String,
    version: u32,
    name: String,
    sweep_id: String,
    shard: String,
    fields: Vec<String>,
    run_ids: Vec<String>,
}

const META: &str = "sweep.json";
const RESULTS: &str = "results.jsonl";
const CSV: &str = "results.csv";

fn io_err(path: &Path, why: &str) -> impl FnOnce(std::io::Error) -> SweepError {
    let (path, why) = (path.to_path_buf(), why.to_owned());
    move |source| SweepError::Io { path, why, source }
}

fn read_meta(dir: &Path) -> Result<Option<Meta>, SweepError> {
    let path = dir.join(META);
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| SweepError::OtherSweep {
                dir: dir.to_path_buf(),
                why: format!("{META} is not a gvcover sweep's ({e})"),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_err(&path, "cannot read")(e)),
    }
}

fn write_meta(dir: &Path, meta: &Meta) -> Result<(), SweepError> {
    let text = serde_json::to_string_pretty(meta).unwrap_or_default() + "\n";
    write_file(dir, META, text.as_bytes())
        .map(|_| ())
        .map_err(io_err(&dir.join(META), "cannot write"))
}

/// Writes `results.jsonl` and `results.csv` in one go (each atomically).
fn write_tables(dir: &Path, fields: &[String], rows: &[Row]) -> Result<(), SweepError> {
    let jsonl: String = rows.iter().map(super::results::json_line).collect();
    write_file(dir, RESULTS, jsonl.as_bytes())
        .map_err(io_err(&dir.join(RESULTS), "cannot write"))?;
    write_file(dir, CSV, csv_table(fields, rows).as_bytes())
        .map_err(io_err(&dir.join(CSV), "cannot write"))?;
    Ok(())
}

/// A panic's message.
fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".to_owned())
}

/// Runs one scenario into `dir`; the row, finished or failed.
fn run_scenario(
    built: Result<crate::Scenario, String>,
    id: String,
    params: serde_json::Map<String, serde_json::Value>,
    seed: Option<u64>,
    dir: &Path,
    keep: bool,
    started: Instant,
) -> Row {
    let result = built.and_then(|scenario| {
        let stop = AtomicBool::new(false);
        let options = RunOptions {
            out_dir: dir.to_path_buf(),
            force: true,
        };
        let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| {
            run(&scenario, &options, &stop, &mut |_, _| ())
        }));
        match outcome {
            Ok(Ok(summary)) => Ok(summary),
            Ok(Err(e)) => Err(chain(&e)),
            Err(p) => Err(format!(
                "the run panicked (a bug): {}",
                panic_text(p.as_ref())
            )),
        }
    });
    if !keep {
        let _ = std::fs::remove_dir_all(dir);
    }
    let wall = started.elapsed().as_secs_f64();
    match result {
        Ok(summary) => {
            let mut row = Row::finished(id, params, seed, &summary);
            row.wall_time_s = wall;
            row
        }
        Err(e) => Row::failed(id, params, seed, e, wall),
    }
}

/// The directory a run writes into.
fn run_dir(out: &Path, id: &str, keep: bool) -> PathBuf {
    if keep {
        out.join("runs").join(id)
    } else {
        out.join(".work").join(id)
    }
}

/// Runs one point of a sweep on its own: the base scenario's text (`base_file` names it in
/// messages), the parameters (field path → value), the seed and the perturbation radius. The row
/// is what `results.jsonl` records for it; the run writes into `out` (kept) or a temporary
/// directory under the system's (removed).
pub fn run_one(
    base_text: &str,
    base_file: &Path,
    params: &[(String, Value)],
    seed: Option<u64>,
    perturb_m: f64,
    out: Option<&Path>,
) -> Row {
    let started = Instant::now();
    let id = run_id(params, seed);
    let json = params_json(params);
    let built = (|| {
        let doc: toml::Table =
            toml::from_str(base_text).map_err(|e| format!("{}: {e}", base_file.display()))?;
        let mut bound = Vec::new();
        for (k, (f, v)) in params.iter().enumerate() {
            let path = FieldPath::parse(f).map_err(|e| format!("field {f:?}: {e}"))?;
            bound.push((path, k, v.clone()));
        }
        build(&doc, &bound, seed, perturb_m, base_file)
            .map(|(_, s)| s)
            .map_err(|e| match e {
                BuildError::Path(_, m) => m,
                BuildError::Invalid(ps) => {
                    let lines: Vec<String> = ps.iter().map(ToString::to_string).collect();
                    format!("{}: {}", base_file.display(), lines.join("; "))
                }
            })
    })();
    let (dir, keep) = match out {
        Some(d) => (d.to_path_buf(), true),
        None => (
            std::env::temp_dir().join(format!(
                "gvcover-run-{}-{id}-{:x}",
                std::process::id(),
                unique()
            )),
            false,
        ),
    };
    run_scenario(built, id, json, seed, &dir, keep, started)
}

/// A value that differs between calls in one process, for temporary names.
fn unique() -> u64 {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    COUNTER.fetch_add(1, Ordering::Relaxed) as u64
}

/// The row of `run`, made in `out`.
fn run_spec(sweep: &Sweep, run: &RunSpec, out: &Path, keep: bool) -> Row {
    let started = Instant::now();
    let built = sweep.scenario(run).map(|(_, s)| s);
    let dir = run_dir(out, &run.run_id, keep);
    run_scenario(
        built,
        run.run_id.clone(),
        params_json(&run.params),
        run.seed,
        &dir,
        keep,
        started,
    )
}

/// The output directory of one sweep (or shard) being made: `sweep.json` checked or written,
/// the rows already in `results.jsonl`, and the appender of new ones. [`execute`] records through
/// it, and so does any caller that schedules the runs itself (the Python package on Dask), so that
/// both resume, refuse and write the same way.
pub struct Recorder {
    dir: PathBuf,
    fields: Vec<String>,
    /// Every run id of this shard, in sweep order.
    order: Vec<String>,
    recorded: std::collections::HashMap<String, Row>,
    appender: Appender,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("dir", &self.dir)
            .field("runs", &self.order.len())
            .field("recorded", &self.recorded.len())
            .finish_non_exhaustive()
    }
}

impl Recorder {
    /// Opens `dir` (created if missing) for `shard` of `sweep`: a directory of another sweep or
    /// shard is refused, one of the same sweep and shard is resumed (a half-written last line is
    /// repaired).
    pub fn open(sweep: &Sweep, shard: Shard, dir: &Path) -> Result<Self, SweepError> {
        std::fs::create_dir_all(dir).map_err(io_err(dir, "cannot create the output directory"))?;
        let meta = Meta {
            format: "gvcover-sweep".into(),
            version: 1,
            name: sweep.file.name.clone(),
            sweep_id: sweep.sweep_id.clone(),
            shard: shard.to_string(),
            fields: sweep.fields(),
            run_ids: sweep.runs.iter().map(|r| r.run_id.clone()).collect(),
        };
        match read_meta(dir)? {
            Some(old) if old.sweep_id != meta.sweep_id => {
                return Err(SweepError::OtherSweep {
                    dir: dir.to_path_buf(),
                    why: format!(
                        "holds the results of another sweep ({:?}, id {}; this one is {}); choose another directory",
                        old.name, old.sweep_id, meta.sweep_id
                    ),
                });
            }
            Some(old) if old.shard != meta.shard => {
                return Err(SweepError::OtherSweep {
                    dir: dir.to_path_buf(),
                    why: format!(
                        "holds shard {} of this sweep, not {}; give each shard its own directory",
                        old.shard, meta.shard
                    ),
                });
            }
            Some(_) => {}
            None if dir.join(RESULTS).exists() => {
                return Err(SweepError::OtherSweep {
                    dir: dir.to_path_buf(),
                    why: format!(
                        "has a {RESULTS} but no {META}: it was not written by gvcover sweep"
                    ),
                });
            }
            None => write_meta(dir, &meta)?,
        }
        let order: Vec<String> = sweep
            .runs
            .iter()
            .filter(|r| shard.holds(r.index))
            .map(|r| r.run_id.clone())
            .collect();
        let results = dir.join(RESULTS);
        let mine: std::collections::HashSet<&String> = order.iter().collect();
        let recorded = read_rows(&results)?
            .into_iter()
            .filter(|r| mine.contains(&r.run_id))
            .map(|r| (r.run_id.clone(), r))
            .collect();
        let appender = Appender::open(&results)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            fields: meta.fields,
            order,
            recorded,
            appender,
        })
    }

    /// Whether the run `run_id` is recorded already.
    pub fn has(&self, run_id: &str) -> bool {
        self.recorded.contains_key(run_id)
    }

    /// How many runs of this shard are recorded.
    pub fn recorded(&self) -> usize {
        self.recorded.len()
    }

    /// Appends `row` to `results.jsonl`, flushed and synced, before the caller reports it. A run
    /// recorded already keeps its first row.
    pub fn record(&mut self, row: Row) -> Result<(), SweepError> {
        if self.has(&row.run_id) {
            return Ok(());
        }
        self.appender.append(&row)?;
        self.recorded.insert(row.run_id.clone(), row);
        Ok(())
    }

    /// Rewrites `results.jsonl` and `results.csv` in sweep order (atomically), removes the runs'
    /// scratch directory, and returns the rows in sweep order with the ids of runs not recorded.
    pub fn finish(mut self) -> Result<(Vec<Row>, Vec<String>), SweepError> {
        let _ = std::fs::remove_dir_all(self.dir.join(".work"));
        let mut rows = Vec::with_capacity(self.order.len());
        let mut missing = Vec::new();
        for id in &self.order {
            match self.recorded.remove(id) {
                Some(r) => rows.push(r),
                None => missing.push(id.clone()),
            }
        }
        write_tables(&self.dir, &self.fields, &rows)?;
        Ok((rows, missing))
    }
}

/// Runs the sweep's share `options.shard` into `options.out_dir`, resuming what is there (module
/// docs). `progress` is called after each run is recorded.
pub fn execute(
    sweep: &Sweep,
    options: &ExecuteOptions,
    progress: &mut dyn FnMut(&Progress<'_>),
) -> Result<Outcome, SweepError> {
    let dir = &options.out_dir;
    let mut recorder = Recorder::open(sweep, options.shard, dir)?;
    let mine = recorder.order.len();
    let todo: Vec<&RunSpec> = sweep
        .runs
        .iter()
        .filter(|r| options.shard.holds(r.index) && !recorder.has(&r.run_id))
        .collect();
    let resumed = mine - todo.len();

    let jobs = options.jobs.max(1).min(todo.len().max(1));
    let next = AtomicUsize::new(0);
    let abort = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<Row>();
    let started = Instant::now();
    let mut failure: Option<SweepError> = None;
    let mut failed = 0usize;
    std::thread::scope(|s| {
        for _ in 0..jobs {
            let tx = tx.clone();
            let (next, abort, todo) = (&next, &abort, &todo);
            s.spawn(move || {
                // Each run single-threaded: its per-agent work on a pool of its own.
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
                loop {
                    if abort.load(Ordering::SeqCst) {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(run) = todo.get(i) else { break };
                    let row = match &pool {
                        Some(p) => p.install(|| run_spec(sweep, run, dir, options.keep_runs)),
                        None => run_spec(sweep, run, dir, options.keep_runs),
                    };
                    if tx.send(row).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut done_now = 0usize;
        for row in rx {
            if failure.is_some() {
                continue;
            }
            let shown = row.clone();
            if let Err(e) = recorder.record(row) {
                abort.store(true, Ordering::SeqCst);
                failure = Some(e);
                continue;
            }
            done_now += 1;
            failed += usize::from(shown.error.is_some());
            let remaining = todo.len() - done_now;
            #[allow(clippy::cast_precision_loss)]
            let eta_s = started.elapsed().as_secs_f64() / done_now as f64 * remaining as f64;
            progress(&Progress {
                done: resumed + done_now,
                total: mine,
                failed,
                eta_s,
                row: &shown,
            });
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    let (rows, missing) = recorder.finish()?;
    Ok(Outcome {
        rows,
        resumed,
        missing,
    })
}

/// Merges the outputs of shards of one sweep into `out`: the table an unsharded sweep gives, in
/// sweep order. Refuses directories of different sweeps; runs that no shard has made are listed in
/// [`Outcome::missing`].
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Outcome, SweepError> {
    let mut first: Option<(PathBuf, Meta)> = None;
    let mut rows: std::collections::HashMap<String, Row> = std::collections::HashMap::new();
    for d in dirs {
        let meta = read_meta(d)?.ok_or_else(|| SweepError::OtherSweep {
            dir: d.clone(),
            why: format!("has no {META}: not the output of gvcover sweep"),
        })?;
        if let Some((d0, m0)) = &first
            && m0.sweep_id != meta.sweep_id
        {
            return Err(SweepError::OtherSweep {
                dir: d.clone(),
                why: format!(
                    "is a shard of another sweep ({:?}, id {}) than {} ({:?}, id {}): only shards of one sweep file can be merged",
                    meta.name,
                    meta.sweep_id,
                    d0.display(),
                    m0.name,
                    m0.sweep_id
                ),
            });
        }
        for r in read_rows(&d.join(RESULTS))? {
            rows.entry(r.run_id.clone()).or_insert(r);
        }
        if first.is_none() {
            first = Some((d.clone(), meta));
        }
    }
    let Some((_, meta)) = first else {
        return Err(SweepError::OtherSweep {
            dir: out.to_path_buf(),
            why: "no shard directories to merge".into(),
        });
    };
    std::fs::create_dir_all(out).map_err(io_err(out, "cannot create the output directory"))?;
    let merged = Meta {
        shard: Shard::ALL.to_string(),
        ..meta
    };
    if let Some(old) = read_meta(out)?
        && (old.sweep_id != merged.sweep_id || old.shard != merged.shard)
        && !dirs.iter().any(|d| d == out)
    {
        return Err(SweepError::OtherSweep {
            dir: out.to_path_buf(),
            why: "already holds the results of another sweep or shard; choose another directory"
                .into(),
        });
    }
    let mut ordered = Vec::new();
    let mut missing = Vec::new();
    for id in &merged.run_ids {
        match rows.remove(id) {
            Some(r) => ordered.push(r),
            None => missing.push(id.clone()),
        }
    }
    write_meta(out, &merged)?;
    write_tables(out, &merged.fields, &ordered)?;
    Ok(Outcome {
        rows: ordered,
        resumed: 0,
        missing,
    })
}
