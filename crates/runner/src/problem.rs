//! Problems found in a scenario file, with the field path and the line and column they concern.

use std::fmt;
use std::ops::Range;
use std::path::PathBuf;

use thiserror::Error;
use toml::de::{DeTable, DeValue};

/// One problem in a scenario file.
///
/// Displayed as `LINE:COLUMN: PATH = VALUE: MESSAGE`, leaving out the parts that are not known,
/// for example `12:16: agents[2].half_fov_deg = 40: must lie in [15, 35] (sensor.half_fov_range_deg)`.
/// [`ScenarioError`] puts the file name in front.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// The field concerned, as a path into the document (`agents[2].half_fov_deg`,
    /// `region.outer`); empty for a TOML syntax error, which concerns no field.
    pub path: String,
    /// The offending value as written in the file (TOML spelling: `nan`, `inf`), when there is one.
    pub value: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
    /// Line number, from 1, when the location is known.
    pub line: Option<usize>,
    /// Column number in characters, from 1, when the location is known.
    pub column: Option<usize>,
    /// The file the line and column are in when it is not the scenario file: the scenario's
    /// `agents_csv` (there the line is the CSV row, the header being line 1).
    pub file: Option<PathBuf>,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let (Some(line), Some(column)) = (self.line, self.column) {
            write!(f, "{line}:{column}: ")?;
        }
        if !self.path.is_empty() {
            write!(f, "{}", self.path)?;
            if let Some(value) = &self.value {
                write!(f, " = {value}")?;
            }
            write!(f, ": ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// Why a scenario could not be loaded.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file could not be read (missing, a directory, not UTF-8, no permission). Remedy: check
    /// the path.
    #[error("{}: cannot read the scenario file: {source}", file.display())]
    Read {
        /// The file, as given.
        file: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a valid scenario: every problem found, one per line, in the order of
    /// validation (TOML syntax errors in file order). Remedy: fix each field named.
    #[error("{}", render_problems(file, problems))]
    Invalid {
        /// The file, as given.
        file: PathBuf,
        /// Every problem found, at least one.
        problems: Vec<Problem>,
    },
}

impl ScenarioError {
    /// The problems of an invalid file (none for a read error).
    pub fn problems(&self) -> &[Problem] {
        match self {
            ScenarioError::Read { .. } => &[],
            ScenarioError::Invalid { problems, .. } => problems,
        }
    }
}

fn render_problems(file: &std::path::Path, problems: &[Problem]) -> String {
    let lines: Vec<String> = problems
        .iter()
        .map(|p| format!("{}:{p}", p.file.as_deref().unwrap_or(file).display()))
        .collect();
    lines.join("\n")
}

/// The text of a scenario file, for turning byte offsets into line and column numbers.
pub(crate) struct Source<'a> {
    text: &'a str,
    line_starts: Vec<usize>,
}

impl<'a> Source<'a> {
    pub(crate) fn new(text: &'a str) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Self { text, line_starts }
    }

    /// Line and column (both from 1, the column in characters) of a byte offset.
    pub(crate) fn line_column(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset).max(1);
        let start = self.line_starts[line - 1];
        let column = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        (line, column)
    }

    /// A problem located at `span` (or nowhere).
    pub(crate) fn problem(
        &self,
        path: impl Into<String>,
        span: Option<Range<usize>>,
        value: Option<String>,
        message: impl Into<String>,
    ) -> Problem {
        let (line, column) = match span {
            Some(s) => {
                let (l, c) = self.line_column(s.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        Problem {
            path: path.into(),
            value,
            message: message.into(),
            line,
            column,
            file: None,
        }
    }

    /// A TOML syntax error, or a type error of the deserializer, as a problem; for the latter the
    /// field path is recovered from the error's span in the parsed document.
    pub(crate) fn toml_problem(
        &self,
        error: &toml::de::Error,
        root: Option<&DeTable<'_>>,
        syntax: bool,
    ) -> Problem {
        let span = error.span();
        let path = match (root, &span) {
            (Some(root), Some(span)) => path_at(root, span.start),
            _ => String::new(),
        };
        let message = tidy_message(error.message());
        let message = if syntax {
            format!("TOML syntax error: {message}")
        } else {
            message
        };
        self.problem(path, span, None, message)
    }
}

/// Rephrases the deserializer's Rust-flavoured words in the user's terms.
fn tidy_message(message: &str) -> String {
    message
        .trim_end()
        .replace("expected f64", "expected a number")
        .replace("expected a sequence", "expected an array")
        .replace("expected a boolean", "expected true or false")
        .replace("wanted string or table", "expected a string")
}

/// The path (`agents[2].half_fov_deg`) of the innermost key or value of `root` whose span holds
/// `offset`; empty if none does.
pub(crate) fn path_at(root: &DeTable<'_>, offset: usize) -> String {
    let mut best: Option<(usize, usize, String)> = None;
    walk_table(root, "", offset, 0, &mut best);
    best.map(|(_, _, p)| p).unwrap_or_default()
}

fn consider(
    span: Range<usize>,
    path: &str,
    offset: usize,
    depth: usize,
    best: &mut Option<(usize, usize, String)>,
) {
    let end = span.end.max(span.start + 1);
    if span.start <= offset && offset < end {
        let len = end - span.start;
        let better = match best {
            None => true,
            Some((l, d, _)) => len < *l || (len == *l && depth > *d),
        };
        if better {
            *best = Some((len, depth, path.to_owned()));
        }
    }
}

fn walk_table(
    table: &DeTable<'_>,
    path: &str,
    offset: usize,
    depth: usize,
    best: &mut Option<(usize, usize, String)>,
) {
    for (key, value) in table.iter() {
        let name = key.get_ref();
        let segment = if !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            name.to_string()
        } else {
            format!("{name:?}")
        };
        let p = if path.is_empty() {
            segment
        } else {
            format!("{path}.{segment}")
        };
        consider(key.span(), &p, offset, depth + 1, best);
        consider(value.span(), &p, offset, depth + 1, best);
        walk_value(value.get_ref(), &p, offset, depth + 1, best);
    }
}

fn walk_value(
    value: &DeValue<'_>,
    path: &str,
    offset: usize,
    depth: usize,
    best: &mut Option<(usize, usize, String)>,
) {
    match value {
        DeValue::Table(t) => walk_table(t, path, offset, depth, best),
        DeValue::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                let p = format!("{path}[{i}]");
                consider(v.span(), &p, offset, depth + 1, best);
                walk_value(v.get_ref(), &p, offset, depth + 1, best);
            }
        }
        _ => {}
    }
}

/// An error and every cause below it, `a: b: c`: how the command and the explorer print errors.
pub fn error_chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_count_characters_from_one() {
        let s = Source::new("a = 1\nbé = 2\n");
        assert_eq!(s.line_column(0), (1, 1));
        assert_eq!(s.line_column(4), (1, 5));
        assert_eq!(s.line_column(6), (2, 1));
        // "bé = " is 6 bytes but 5 characters.
        assert_eq!(s.line_column(12), (2, 6));
        assert_eq!(s.line_column(1000), (3, 1));
    }

    #[test]
    fn path_at_finds_the_innermost_field() {
        let text = "name = \"x\"\n[[agents]]\nposition = [1, 2]\n[[agents]]\nposition = [3, 4]\n";
        let root = DeTable::parse(text).expect("valid TOML");
        let root = root.get_ref();
        let four = text.rfind('4').expect("a 4 in the text");
        assert_eq!(path_at(root, four), "agents[1].position[1]");
        let key = text.rfind("position").expect("a key in the text");
        assert_eq!(path_at(root, key), "agents[1].position");
        assert_eq!(path_at(root, 0), "name");
    }

    #[test]
    fn problem_display_leaves_out_unknown_parts() {
        let p = Problem {
            path: "agents[2].half_fov_deg".into(),
            value: Some("40".into()),
            message: "must lie in [15, 35]".into(),
            line: Some(12),
            column: Some(16),
            file: None,
        };
        assert_eq!(
            p.to_string(),
            "12:16: agents[2].half_fov_deg = 40: must lie in [15, 35]"
        );
        let q = Problem {
            path: "name".into(),
            value: None,
            message: "is required".into(),
            line: None,
            column: None,
            file: None,
        };
        assert_eq!(q.to_string(), "name: is required");
    }
}
