//! `cargo xtask perf-plot`: the criterion medians of the scale benchmarks against the swarm size,
//! on log-log axes, with the C++ reference figures of the scale issue, in
//! `docs/figures/performance-loglog.png`; with `--table`, also a markdown table of the medians
//! on stdout (for `docs/performance.md`).
//!
//! It reads `<criterion>/<group>/<n>/new/estimates.json` (`median.point_estimate`, nanoseconds)
//! for the groups of [`GROUPS`], where `<criterion>` is `$CARGO_TARGET_DIR/criterion` (or
//! `target/criterion`) unless `--criterion DIR` says otherwise. It runs no benchmark: the figures
//! are whatever criterion last measured, so the table gives the time each file was written.
//! A group or size without results is reported on stderr and left out; no results at all is an
//! error naming the directory and the command that makes them.
//!
//! The chart is [`gvcover_plot::log_log_chart`] (its embedded font, its atomic write): the swarm
//! size `N` against the median time in milliseconds, both on logarithmic axes. Measured groups
//! are solid lines with circle markers, each in its own palette colour; each C++ reference is a
//! dashed line with cross markers in the colour of the group it compares with.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use anyhow::{Context, Result, bail};
use gvcover_plot::{LogSeries, Style, log_log_chart};
use serde::Deserialize;

/// The criterion groups read, in plot (and colour) order, with their legend names.
pub(crate) const GROUPS: [(&str, &str); 5] = [
    ("gv_partition", "GV partition"),
    ("gv_step", "GV control step (disk, gradient)"),
    ("ptz_step", "PTZ control step"),
    ("evaluate_disk", "evaluate_disk (cells, H, coverage)"),
    ("gv_gradient", "GV partition + gradient"),
];

/// One reference curve from the scale issue (a C++ implementation on the same workload).
pub(crate) struct Reference {
    /// What was measured; the legend reads "`name` (C++ reference, issue)".
    pub(crate) name: &'static str,
    /// Palette colour: that of the group of [`GROUPS`] it compares with, or a free one.
    pub(crate) colour: usize,
    /// `(n, seconds)`.
    pub(crate) points: &'static [(f64, f64)],
}

/// The C++ figures quoted in the scale issue.
pub(crate) const REFERENCES: [Reference; 3] = [
    Reference {
        name: "GV partition, all pairs",
        // Palette colour 5 (reddish purple): no measured group is all-pairs.
        colour: 5,
        points: &[(100.0, 0.298), (1000.0, 28.6)],
    },
    Reference {
        name: "per-agent cell, neighbour rule",
        colour: 0, // gv_partition
        points: &[(100.0, 0.0145), (1000.0, 0.150), (3000.0, 0.493)],
    },
    Reference {
        name: "full control step",
        colour: 1, // gv_step
        points: &[(100.0, 0.029), (1000.0, 0.323), (3000.0, 1.0)],
    },
];

/// What the command was asked to do.
pub(crate) struct Options {
    /// Criterion's output directory (`target/criterion`).
    pub(crate) criterion: PathBuf,
    /// The PNG (or SVG) to write.
    pub(crate) out: PathBuf,
    /// Print the markdown table of the medians to stdout.
    pub(crate) table: bool,
    /// Skip the figure.
    pub(crate) no_plot: bool,
}

impl Options {
    /// The defaults for the workspace at `root`: criterion's directory under
    /// `$CARGO_TARGET_DIR` (else `root/target`), the figure in `docs/figures/`.
    pub(crate) fn defaults(root: &Path) -> Self {
        let target =
            std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
        Self {
            criterion: target.join("criterion"),
            out: root.join("docs/figures/performance-loglog.png"),
            table: false,
            no_plot: false,
        }
    }
}

/// The part of criterion's `estimates.json` that is read.
#[derive(Debug, Deserialize)]
struct Estimates {
    median: Estimate,
}

#[derive(Debug, Deserialize)]
struct Estimate {
    /// Nanoseconds.
    point_estimate: f64,
}

/// One measured median.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Median {
    /// Swarm size.
    pub(crate) n: usize,
    /// Criterion's median, nanoseconds.
    pub(crate) median_ns: f64,
    /// When the estimates file was written, if the file system says.
    pub(crate) written: Option<SystemTime>,
}

/// What was found for one group.
#[derive(Debug, Default)]
pub(crate) struct GroupResults {
    /// The medians, by increasing `n`.
    pub(crate) medians: Vec<Median>,
    /// What was looked for and not found (the group's directory, or a size's estimates file).
    pub(crate) missing: Vec<PathBuf>,
}

/// The estimates file of one benchmark.
fn estimates_path(criterion: &Path, group: &str, n: usize) -> PathBuf {
    criterion
        .join(group)
        .join(n.to_string())
        .join("new/estimates.json")
}

/// `median.point_estimate` of a criterion `estimates.json`, nanoseconds: an error that names the
/// file if it is missing, unreadable, not criterion's format, or not a positive finite time.
pub(crate) fn read_median_ns(path: &Path) -> Result<f64> {
    let text = std::fs::read_to_string(path).with_context(|| {
        format!(
            "reading {} (criterion writes it: run `cargo bench -p gvcover-benches`)",
            path.display()
        )
    })?;
    let e: Estimates = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a criterion estimates file (no median.point_estimate)",
            path.display()
        )
    })?;
    let t = e.median.point_estimate;
    if !(t > 0.0 && t.is_finite()) {
        bail!(
            "{}: median.point_estimate is {t}, not a positive time",
            path.display()
        );
    }
    Ok(t)
}

/// The medians of `group` under `criterion`: every subdirectory named by a number `n` with a
/// `new/estimates.json`. A missing group directory or estimates file is recorded in
/// [`GroupResults::missing`], not an error; a file that is there but unreadable is one.
pub(crate) fn read_group(criterion: &Path, group: &str) -> Result<GroupResults> {
    let dir = criterion.join(group);
    let mut results = GroupResults::default();
    let entries = match std::fs::read_dir(&dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            results.missing.push(dir);
            return Ok(results);
        }
        Err(e) => return Err(e).with_context(|| format!("listing {}", dir.display())),
    };
    let mut sizes = Vec::new();
    for entry in entries {
        let entry = entry.with_context(|| format!("listing {}", dir.display()))?;
        // Criterion also keeps `report/` and the like here; only sizes are benchmarks.
        if let Some(n) = entry
            .file_name()
            .to_str()
            .and_then(|s| s.parse::<usize>().ok())
        {
            sizes.push(n);
        }
    }
    sizes.sort_unstable();
    for n in sizes {
        let path = estimates_path(criterion, group, n);
        if !path.is_file() {
            results.missing.push(path);
            continue;
        }
        let median_ns = read_median_ns(&path)?;
        let written = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
        results.medians.push(Median {
            n,
            median_ns,
            written,
        });
    }
    Ok(results)
}

/// `YYYY-MM-DD HH:MM` (UTC) of a time after 1970, from the civil-from-days algorithm of Howard
/// Hinnant ("chrono-compatible low-level date algorithms").
pub(crate) fn utc_minute(t: SystemTime) -> Option<String> {
    let s = t.duration_since(SystemTime::UNIX_EPOCH).ok()?.as_secs();
    let days = i64::try_from(s / 86_400).ok()?;
    let (hh, mm) = ((s % 86_400) / 3600, (s % 3600) / 60);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    Some(format!("{y:04}-{m:02}-{d:02} {hh:02}:{mm:02}"))
}

/// A time in nanoseconds with three significant digits and a unit (µs, ms or s).
pub(crate) fn human_time(ns: f64) -> String {
    let (v, unit) = if ns >= 1e9 {
        (ns * 1e-9, "s")
    } else if ns >= 1e6 {
        (ns * 1e-6, "ms")
    } else {
        (ns * 1e-3, "µs")
    };
    let digits = if v >= 100.0 {
        0
    } else if v >= 10.0 {
        1
    } else {
        2
    };
    format!("{v:.digits$} {unit}")
}

/// The markdown table of the medians: group, `n`, median, time per agent, when measured.
pub(crate) fn table(results: &[(&str, GroupResults)]) -> String {
    let mut t = String::from(
        "| benchmark | n | median | per agent | measured (UTC) |\n|---|---:|---:|---:|---|\n",
    );
    for (group, r) in results {
        for m in &r.medians {
            let when = m.written.and_then(utc_minute).unwrap_or_else(|| "?".into());
            let _ = writeln!(
                t,
                "| `{group}` | {} | {} | {} | {when} |",
                thousands(m.n),
                human_time(m.median_ns),
                human_time(m.median_ns / m.n as f64),
            );
        }
    }
    t
}

/// `n` with commas between thousands: `100000` → `100,000`.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The series of the chart, `(N, milliseconds)`: the measured groups first, in the order and
/// colours of [`GROUPS`] (solid, circles), then the references of [`REFERENCES`] (dashed,
/// crosses). A group without results has no points, hence no line and no legend entry.
pub(crate) fn chart_series(results: &[(&str, GroupResults)]) -> Vec<LogSeries> {
    let measured = GROUPS.iter().enumerate().map(|(k, (group, name))| {
        let points = results
            .iter()
            .find(|(g, _)| g == group)
            .map(|(_, r)| {
                r.medians
                    .iter()
                    .map(|m| (m.n as f64, m.median_ns * 1e-6))
                    .collect()
            })
            .unwrap_or_default();
        LogSeries {
            name: (*name).to_owned(),
            points,
            colour: k,
            dashed: false,
            markers: true,
        }
    });
    let references = REFERENCES.iter().map(|r| LogSeries {
        name: format!("{} (C++ reference, issue)", r.name),
        points: r.points.iter().map(|&(n, s)| (n, s * 1e3)).collect(),
        colour: r.colour,
        dashed: true,
        markers: true,
    });
    measured.chain(references).collect()
}

/// Runs the command.
pub(crate) fn perf_plot(options: &Options) -> Result<()> {
    let mut results = Vec::new();
    for (group, _) in GROUPS {
        let r = read_group(&options.criterion, group)?;
        for m in &r.missing {
            eprintln!("no results: {}", m.display());
        }
        results.push((group, r));
    }
    if results.iter().all(|(_, r)| r.medians.is_empty()) {
        bail!(
            "no criterion results under {}: run `cargo bench -p gvcover-benches --bench control` \
             and `--bench gv_partition` first (with the same CARGO_TARGET_DIR), or pass \
             --criterion DIR",
            options.criterion.display()
        );
    }
    if options.table {
        use std::io::Write as _;
        std::io::stdout()
            .lock()
            .write_all(table(&results).as_bytes())
            .context("writing the table to stdout")?;
    }
    if !options.no_plot {
        if let Some(dir) = options.out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        log_log_chart(
            &options.out,
            "Median time against swarm size",
            "agents N",
            "median time (ms)",
            &chart_series(&results),
            &Style {
                width: 1000,
                height: 750,
            },
        )
        .with_context(|| format!("drawing {}", options.out.display()))?;
        eprintln!("wrote {}", options.out.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty scratch directory for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("xtask-perf-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn write_estimate(criterion: &Path, group: &str, n: usize, median_ns: f64) {
        let path = estimates_path(criterion, group, n);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        let json = format!(
            r#"{{"mean":{{"point_estimate":1.0,"standard_error":0.1}},"median":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":2.0}},"point_estimate":{median_ns},"standard_error":0.5}}}}"#
        );
        std::fs::write(path, json).unwrap();
    }

    #[test]
    fn missing_estimates_file_is_an_error_naming_it_and_the_bench_command() {
        let dir = scratch("missing");
        let path = dir.join("gv_step/1000/new/estimates.json");
        let message = format!("{:#}", read_median_ns(&path).unwrap_err());
        assert!(message.contains(&path.display().to_string()), "{message}");
        assert!(
            message.contains("cargo bench -p gvcover-benches"),
            "{message}"
        );
    }

    #[test]
    fn present_estimates_file_gives_its_median() {
        let dir = scratch("present");
        write_estimate(&dir, "gv_step", 1000, 157_597_742.062_5);
        let t = read_median_ns(&estimates_path(&dir, "gv_step", 1000)).unwrap();
        assert_eq!(t, 157_597_742.062_5);
    }

    #[test]
    fn malformed_or_non_positive_estimates_are_errors() {
        let dir = scratch("malformed");
        let path = dir.join("estimates.json");
        std::fs::write(&path, r#"{"mean":{"point_estimate":1.0}}"#).unwrap();
        let message = format!("{:#}", read_median_ns(&path).unwrap_err());
        assert!(
            message.contains("not a criterion estimates file"),
            "{message}"
        );
        std::fs::write(&path, r#"{"median":{"point_estimate":-3.0}}"#).unwrap();
        assert!(read_median_ns(&path).is_err());
    }

    #[test]
    fn group_reads_sizes_in_numeric_order_and_records_what_is_missing() {
        let dir = scratch("group");
        write_estimate(&dir, "gv_partition", 10000, 4.0e8);
        write_estimate(&dir, "gv_partition", 300, 1.2e7);
        write_estimate(&dir, "gv_partition", 1000, 4.0e7);
        std::fs::create_dir_all(dir.join("gv_partition/report")).unwrap();
        std::fs::create_dir_all(dir.join("gv_partition/3000/base")).unwrap();
        let r = read_group(&dir, "gv_partition").unwrap();
        let got: Vec<(usize, f64)> = r.medians.iter().map(|m| (m.n, m.median_ns)).collect();
        assert_eq!(got, vec![(300, 1.2e7), (1000, 4.0e7), (10000, 4.0e8)]);
        assert_eq!(r.missing, vec![estimates_path(&dir, "gv_partition", 3000)]);
        let none = read_group(&dir, "gv_step").unwrap();
        assert!(none.medians.is_empty());
        assert_eq!(none.missing, vec![dir.join("gv_step")]);
    }

    #[test]
    fn no_results_at_all_is_a_clear_error() {
        let dir = scratch("empty");
        let options = Options {
            criterion: dir.join("criterion"),
            out: dir.join("plot.png"),
            table: false,
            no_plot: false,
        };
        let message = format!("{:#}", perf_plot(&options).unwrap_err());
        assert!(
            message.starts_with("no criterion results under"),
            "{message}"
        );
        assert!(!options.out.exists());
    }

    #[test]
    fn plot_and_table_from_results() {
        let dir = scratch("plot");
        let criterion = dir.join("criterion");
        for (n, t) in [(100, 1.5e7), (300, 4.6e7), (1000, 1.56e8)] {
            write_estimate(&criterion, "gv_step", n, t);
        }
        write_estimate(&criterion, "gv_partition", 1000, 4.0e7);
        let options = Options {
            criterion: criterion.clone(),
            out: dir.join("figures/perf.png"),
            table: false,
            no_plot: false,
        };
        perf_plot(&options).unwrap();
        let png = std::fs::read(&options.out).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
        let results: Vec<(&str, GroupResults)> = ["gv_partition", "gv_step"]
            .into_iter()
            .map(|g| (g, read_group(&criterion, g).unwrap()))
            .collect();
        let t = table(&results);
        assert!(
            t.contains("| `gv_partition` | 1,000 | 40.0 ms | 40.0 µs |"),
            "{t}"
        );
        assert!(t.contains("| `gv_step` | 100 | 15.0 ms | 150 µs |"), "{t}");
        assert_eq!(t.lines().count(), 2 + 4);
    }

    #[test]
    fn references_take_the_colour_of_the_group_they_compare_with() {
        let series = chart_series(&[]);
        assert_eq!(series.len(), GROUPS.len() + REFERENCES.len());
        let k = GROUPS.len();
        assert_eq!(series[0].name, "GV partition");
        assert!(series[..k].iter().all(|s| !s.dashed && s.markers));
        assert!(series[k..].iter().all(|s| s.dashed && s.markers));
        let colour_of = |name: &str| {
            series
                .iter()
                .find(|s| s.name == name)
                .map(|s| s.colour)
                .unwrap()
        };
        assert_eq!(
            colour_of("per-agent cell, neighbour rule (C++ reference, issue)"),
            colour_of("GV partition")
        );
        assert_eq!(
            colour_of("full control step (C++ reference, issue)"),
            colour_of("GV control step (disk, gradient)")
        );
        // The all-pairs reference compares with no measured group: a colour of its own.
        let all_pairs = colour_of("GV partition, all pairs (C++ reference, issue)");
        assert!(series[..k].iter().all(|s| s.colour != all_pairs));
        // Measured groups without results draw nothing.
        assert!(series[..k].iter().all(|s| s.points.is_empty()));
    }

    #[test]
    fn points_are_agents_and_milliseconds() {
        let dir = scratch("units");
        write_estimate(&dir, "gv_step", 1000, 1.56e8);
        let results = vec![("gv_step", read_group(&dir, "gv_step").unwrap())];
        let series = chart_series(&results);
        let step = series
            .iter()
            .find(|s| s.name.starts_with("GV control step"))
            .unwrap();
        assert_eq!(step.points, vec![(1000.0, 156.0)]);
        let reference = series
            .iter()
            .find(|s| s.name.starts_with("full control step"))
            .unwrap();
        assert_eq!(reference.points[1], (1000.0, 323.0));
    }

    #[test]
    fn utc_minute_and_human_units() {
        let t = SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
        assert_eq!(utc_minute(t).as_deref(), Some("2001-09-09 01:46"));
        assert_eq!(
            utc_minute(SystemTime::UNIX_EPOCH).as_deref(),
            Some("1970-01-01 00:00")
        );
        assert_eq!(human_time(4.2e6), "4.20 ms");
        assert_eq!(human_time(5.0e9), "5.00 s");
        assert_eq!(human_time(41_500.0), "41.5 µs");
        assert_eq!(human_time(2.3e9), "2.30 s");
        assert_eq!(thousands(100_000), "100,000");
        assert_eq!(thousands(300), "300");
    }
}
