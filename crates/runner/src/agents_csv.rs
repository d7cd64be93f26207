//! `agents_csv = "agents.csv"`: a scenario's agents as the rows of a CSV file beside it.
//!
//! The file has a header row naming its columns, then one row per agent, in order. The columns
//! are named like the agent fields of a `[[agents]]` table: `x`, `y` (required), `z`, `pan_deg`,
//! `tilt_deg`, `half_fov_deg`, `radius`, `uncertainty_horizontal`, `uncertainty_vertical`, in any
//! order, each at most once; an empty cell is a field left out (its default applies). Fields are
//! separated by commas, surrounding spaces are ignored, there is no quoting (every value is a
//! number).
//!
//! This module only reads the text into the same raw agents a TOML file gives
//! ([`RawAgent`], with byte spans into the CSV text), so that validation checks them with the
//! same rules and messages; a problem's line and column are then the CSV file's (the header is
//! line 1).

use std::ops::Range;

use toml::Spanned;

use crate::format::{Num, RawAgent, RawUncertainty};

/// The columns a CSV file of agents may have.
pub(crate) const COLUMNS: [&str; 9] = [
    "x",
    "y",
    "z",
    "pan_deg",
    "tilt_deg",
    "half_fov_deg",
    "radius",
    "uncertainty_horizontal",
    "uncertainty_vertical",
];

/// A problem found while reading the rows, before validation: where (a byte span into the CSV
/// text), the field path, the value as written and the message.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RowProblem {
    pub(crate) path: String,
    pub(crate) span: Range<usize>,
    pub(crate) value: Option<String>,
    pub(crate) message: String,
}

/// The rows of a CSV file of agents as raw agents, and every problem met reading them. The list's
/// span is the whole text.
pub(crate) fn read_rows(text: &str) -> (Spanned<Vec<Spanned<RawAgent>>>, Vec<RowProblem>) {
    let mut problems = Vec::new();
    let mut agents = Vec::new();
    let mut lines = lines(text).filter(|(_, line)| !line.trim().is_empty());
    let Some((header_start, header)) = lines.next() else {
        problems.push(RowProblem {
            path: "agents_csv".into(),
            span: 0..0,
            value: None,
            message: format!(
                "the file is empty: it needs a header row naming its columns ({}) and one row per agent",
                COLUMNS.join(", ")
            ),
        });
        return (Spanned::new(0..text.len(), agents), problems);
    };
    // Which agent field each column holds.
    let mut columns: Vec<Option<usize>> = Vec::new();
    let mut seen = [false; COLUMNS.len()];
    for (start, name) in fields(header) {
        let span = header_start + start..header_start + start + name.len();
        match COLUMNS.iter().position(|&c| c == name) {
            Some(k) if seen[k] => {
                problems.push(RowProblem {
                    path: "agents_csv".into(),
                    span,
                    value: Some(name.to_owned()),
                    message: "this column appears twice in the header".into(),
                });
                columns.push(None);
            }
            Some(k) => {
                seen[k] = true;
                columns.push(Some(k));
            }
            None => {
                problems.push(RowProblem {
                    path: "agents_csv".into(),
                    span,
                    value: Some(format!("{name:?}")),
                    message: format!(
                        "unknown column in the header; the columns are {}",
                        COLUMNS.join(", ")
                    ),
                });
                columns.push(None);
            }
        }
    }
    for required in ["x", "y"] {
        if !COLUMNS
            .iter()
            .zip(seen)
            .any(|(&c, there)| c == required && there)
        {
            problems.push(RowProblem {
                path: "agents_csv".into(),
                span: header_start..header_start + header.len(),
                value: None,
                message: format!("the header has no column {required}; x and y are required"),
            });
        }
    }
    if !problems.is_empty() {
        return (Spanned::new(0..text.len(), agents), problems);
    }
    for (i, (line_start, line)) in lines.enumerate() {
        let row = line_start..line_start + line.len();
        let mut values: [Option<Num>; COLUMNS.len()] = Default::default();
        let mut count = 0;
        for (start, cell) in fields(line) {
            count += 1;
            let Some(Some(k)) = columns.get(count - 1) else {
                continue;
            };
            if cell.is_empty() {
                continue;
            }
            let span = line_start + start..line_start + start + cell.len();
            match cell.parse::<f64>() {
                Ok(v) => values[*k] = Some(Spanned::new(span, v)),
                Err(_) => problems.push(RowProblem {
                    path: format!("agents[{i}].{}", COLUMNS[*k]),
                    span,
                    value: Some(format!("{cell:?}")),
                    message: "must be a number".into(),
                }),
            }
        }
        if count != columns.len() {
            problems.push(RowProblem {
                path: format!("agents[{i}]"),
                span: row.clone(),
                value: None,
                message: format!(
                    "the row has {count} field{}, the header {} columns",
                    if count == 1 { "" } else { "s" },
                    columns.len()
                ),
            });
            continue;
        }
        agents.push(Spanned::new(row, raw_agent(values)));
    }
    (Spanned::new(0..text.len(), agents), problems)
}

/// The raw agent of one row's values (in the order of [`COLUMNS`]).
fn raw_agent(values: [Option<Num>; COLUMNS.len()]) -> RawAgent {
    let [
        x,
        y,
        z,
        pan_deg,
        tilt_deg,
        half_fov_deg,
        radius,
        horizontal,
        vertical,
    ] = values;
    let position = match (x, y) {
        (Some(x), Some(y)) => {
            let mut span = x.span().start.min(y.span().start)..x.span().end.max(y.span().end);
            let mut list = vec![x, y];
            if let Some(z) = z {
                span = span.start.min(z.span().start)..span.end.max(z.span().end);
                list.push(z);
            }
            Some(Spanned::new(span, list))
        }
        _ => None,
    };
    let uncertainty = match (&horizontal, &vertical) {
        (None, None) => None,
        (h, v) => {
            let spans = h.iter().chain(v.iter()).map(Spanned::span);
            let span = spans
                .reduce(|a, b| a.start.min(b.start)..a.end.max(b.end))
                .unwrap_or(0..0);
            Some(Spanned::new(
                span,
                RawUncertainty {
                    horizontal,
                    vertical,
                },
            ))
        }
    };
    RawAgent {
        position,
        position_lonlat: None,
        altitude_m: None,
        pan_deg,
        tilt_deg,
        half_fov_deg,
        radius,
        uncertainty,
    }
}

/// The lines of `text` with their byte offsets, without line terminators (`\n` or `\r\n`).
fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut start = 0;
    text.split_inclusive('\n').map(move |raw| {
        let at = start;
        start += raw.len();
        let line = raw.strip_suffix('\n').unwrap_or(raw);
        (at, line.strip_suffix('\r').unwrap_or(line))
    })
}

/// The comma-separated fields of a line, trimmed, with their byte offsets in it.
fn fields(line: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut start = 0;
    line.split(',').map(move |raw| {
        let at = start;
        start += raw.len() + 1;
        let trimmed = raw.trim_start();
        let lead = raw.len() - trimmed.len();
        (at + lead, trimmed.trim_end())
    })
}

/// The CSV text of agents whose fields are given as `(column, value)` pairs, one list per agent
/// with the same columns in the same order: the header, then one row per agent, each number in
/// Rust's shortest round-trip form.
pub(crate) fn write_rows(rows: &[Vec<(&'static str, f64)>]) -> String {
    let mut out = String::new();
    let Some(first) = rows.first() else {
        return out;
    };
    let header: Vec<&str> = first.iter().map(|(c, _)| *c).collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for row in rows {
        for (k, (_, v)) in row.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            out.push_str(&v.to_string());
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_become_raw_agents_with_spans_into_the_text() {
        let text = "x, y,radius\r\n1,2, 0.5\n\n3,4,\n";
        let (list, problems) = read_rows(text);
        assert!(problems.is_empty(), "{problems:?}");
        let agents = list.get_ref();
        assert_eq!(agents.len(), 2);
        let a = agents[0].get_ref();
        let position = a.position.as_ref().expect("x and y");
        let values: Vec<f64> = position.get_ref().iter().map(|n| *n.get_ref()).collect();
        assert_eq!(values, [1.0, 2.0]);
        let r = a.radius.as_ref().expect("radius");
        assert_eq!(&text[r.span()], "0.5");
        assert!(agents[1].get_ref().radius.is_none(), "an empty cell");
        assert_eq!(&text[agents[1].span()], "3,4,");
    }

    #[test]
    fn header_and_row_problems_are_located() {
        let (_, problems) = read_rows("x,y,radius,colour\n");
        assert_eq!(problems.len(), 1);
        assert_eq!(problems[0].span, 11..17);
        let (_, problems) = read_rows("x,radius\n");
        assert!(problems[0].message.contains("no column y"));
        let (_, problems) = read_rows("x,y,x\n");
        assert!(problems[0].message.contains("twice"));
        let text = "x,y,radius\n1,2,abc\n1,2\n";
        let (list, problems) = read_rows(text);
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert_eq!(problems[0].path, "agents[0].radius");
        assert_eq!(&text[problems[0].span.clone()], "abc");
        assert_eq!(problems[1].path, "agents[1]");
        assert_eq!(
            list.get_ref().len(),
            1,
            "the row of the wrong length is left out"
        );
        let (_, problems) = read_rows(" \n");
        assert!(problems[0].message.contains("empty"));
    }

    #[test]
    fn written_rows_read_back() {
        let rows = vec![
            vec![("x", 0.1), ("y", -0.0), ("radius", 1e-7)],
            vec![("x", 1e300), ("y", 2.0), ("radius", 0.5)],
        ];
        let text = write_rows(&rows);
        let (list, problems) = read_rows(&text);
        assert!(problems.is_empty());
        for (row, agent) in rows.iter().zip(list.get_ref()) {
            let a = agent.get_ref();
            let p = a.position.as_ref().expect("position").get_ref();
            assert_eq!(p[0].get_ref().to_bits(), row[0].1.to_bits());
            assert_eq!(p[1].get_ref().to_bits(), row[1].1.to_bits());
            let r = a.radius.as_ref().expect("radius");
            assert_eq!(r.get_ref().to_bits(), row[2].1.to_bits());
        }
    }
}
