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
//! The chart is [`gvcover_plot::line_chart`] (its embedded font, its atomic write) of the
//! base-10 logarithms of `n` and of the time in milliseconds: that chart has linear axes only,
//! so the axes are labelled as logarithms. Measured groups are solid lines with square markers;
//! the C++ references are dashed lines with cross markers, in the colour of the group they
//! compare with (series `k` of a line chart takes palette colour `k`, so the series list is
//! padded with empty series to place each one).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use anyhow::{Context, Result, bail};
use gvcover_plot::palette::AGENT_COLOURS;
use gvcover_plot::{Series, Style, line_chart};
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
    /// Legend name.
    pub(crate) name: &'static str,
    /// Palette colour: that of the group of [`GROUPS`] it compares with, or a free one.
    pub(crate) colour: usize,
    /// `(n, seconds)`.
    pub(crate) points: &'static [(f64, f64)],
}

/// The C++ figures quoted in the scale issue.
pub(crate) const REFERENCES: [Reference; 3] = [
    Reference {
        name: "C++ GV partition, all pairs",
        // Palette colour 5 (reddish purple): no measured group is all-pairs.
        colour: 5,
        points: &[(100.0, 0.298), (1000.0, 28.6)],
    },
    Reference {
        name: "C++ per-agent cell, neighbour rule",
        colour: 0, // gv_partition
        points: &[(100.0, 0.0145), (1000.0, 0.150), (3000.0, 0.493)],
    },
    Reference {
        name: "C++ full control step",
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

/// A point that breaks a line of a [`line_chart`].
const BREAK: (f64, f64) = (f64::NAN, f64::NAN);

/// Dashes along the polyline `pts` (in data units), `dash` long with `gap` between them, lengths
/// measured after dividing `x` by `scale.0` and `y` by `scale.1`; the dashes are separated by
/// [`BREAK`] points.
fn dashed(pts: &[(f64, f64)], scale: (f64, f64), dash: f64, gap: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0) / scale.0).hypot((b.1 - a.1) / scale.1);
        if !(len > 0.0 && len.is_finite()) {
            continue;
        }
        let at = |s: f64| {
            let u = (s / len).min(1.0);
            (a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1))
        };
        let mut s = 0.0;
        while s < len {
            out.push(at(s));
            out.push(at(s + dash));
            out.push(BREAK);
            s += dash + gap;
        }
    }
    out
}

/// Marker outlines around each point, `half` (in the units of `scale`, as in [`dashed`]) from the
/// centre: a cross (×) or a square.
fn markers(pts: &[(f64, f64)], scale: (f64, f64), half: f64, cross: bool) -> Vec<(f64, f64)> {
    let (hx, hy) = (half * scale.0, half * scale.1);
    let mut out = Vec::new();
    for &(x, y) in pts {
        if cross {
            out.extend([(x - hx, y - hy), (x + hx, y + hy), BREAK]);
            out.extend([(x - hx, y + hy), (x + hx, y - hy), BREAK]);
        } else {
            out.extend([
                (x - hx, y - hy),
                (x + hx, y - hy),
                (x + hx, y + hy),
                (x - hx, y + hy),
                (x - hx, y - hy),
                BREAK,
            ]);
        }
    }
    out
}

/// `(log10 n, log10 milliseconds)`.
fn log_point(n: f64, seconds: f64) -> (f64, f64) {
    (n.log10(), (seconds * 1e3).log10())
}

/// The series of the chart: the measured groups first (series `k` in palette colour `k`), then
/// the references, each at position `palette length + colour`, with empty series between.
pub(crate) fn chart_series(results: &[(&str, GroupResults)]) -> Vec<Series> {
    let measured: Vec<(String, Vec<(f64, f64)>)> = GROUPS
        .iter()
        .map(|(group, name)| {
            let pts = results
                .iter()
                .find(|(g, _)| g == group)
                .map(|(_, r)| {
                    r.medians
                        .iter()
                        .map(|m| log_point(m.n as f64, m.median_ns * 1e-9))
                        .collect()
                })
                .unwrap_or_default();
            ((*name).to_owned(), pts)
        })
        .collect();
    let references: Vec<Vec<(f64, f64)>> = REFERENCES
        .iter()
        .map(|r| r.points.iter().map(|&(n, t)| log_point(n, t)).collect())
        .collect();
    // Marker and dash sizes relative to the spans of the data, so they look alike on both axes.
    let all = measured
        .iter()
        .flat_map(|(_, p)| p.iter())
        .chain(references.iter().flatten());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in all {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let span = |lo: f64, hi: f64| if hi > lo { hi - lo } else { 1.0 };
    let scale = (span(x0, x1), span(y0, y1));

    let mut series: Vec<Series> = measured
        .into_iter()
        .map(|(name, pts)| {
            let mut points = pts.clone();
            points.push(BREAK);
            points.extend(markers(&pts, scale, 0.006, false));
            Series { name, points }
        })
        .collect();
    for (r, pts) in REFERENCES.iter().zip(references) {
        let at = AGENT_COLOURS.len() + r.colour;
        if series.len() <= at {
            series.resize_with(at + 1, Series::default);
        }
        let mut points = dashed(&pts, scale, 0.018, 0.012);
        points.extend(markers(&pts, scale, 0.009, true));
        series[at] = Series {
            name: format!("{} (issue)", r.name),
            points,
        };
    }
    series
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
        line_chart(
            &options.out,
            "Median time against swarm size (log-log)",
            "log₁₀ N (agents)",
            "log₁₀ median time (ms)",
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
        let k = AGENT_COLOURS.len();
        assert_eq!(series[0].name, "GV partition");
        assert_eq!(series[k].name, "C++ per-agent cell, neighbour rule (issue)");
        assert_eq!(series[k + 1].name, "C++ full control step (issue)");
        assert_eq!(series[k + 5].name, "C++ GV partition, all pairs (issue)");
        // Placeholders draw nothing and have no legend entry.
        assert!(series[k + 2].name.is_empty() && series[k + 2].points.is_empty());
        // Measured groups without results draw nothing either.
        assert!(series[0].points.iter().all(|p| p.0.is_nan()));
    }

    #[test]
    fn dashes_cover_the_segment_with_breaks_between() {
        let d = dashed(&[(0.0, 0.0), (1.0, 0.0)], (1.0, 1.0), 0.2, 0.1);
        // Dashes start at 0, 0.3, 0.6 and 0.9 (the last one cut at the end).
        let starts: Vec<f64> = d.chunks(3).map(|c| c[0].0).collect();
        assert_eq!(starts.len(), 4);
        for (s, want) in starts.iter().zip([0.0, 0.3, 0.6, 0.9]) {
            assert!((s - want).abs() < 1e-12, "{starts:?}");
        }
        assert_eq!(d[d.len() - 2], (1.0, 0.0));
        assert!(d.chunks(3).all(|c| c[2].0.is_nan()));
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
