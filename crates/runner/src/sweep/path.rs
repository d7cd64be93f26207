//! Field paths into a scenario's TOML document: `control.gains.zoom`, `agents[*].half_fov_deg`,
//! `agents[2].position[0]`, `density.covariance[1][1]`.
//!
//! A path is keys separated by dots, each key followed by any number of indices: `[k]` (one
//! element, counting from 0) or `[*]` (every element). [`FieldPath::set`] writes a value at the
//! path, creating the tables on the way that the base scenario leaves out (a sweep over
//! `control.monotone` when the base file does not say), but never array elements: an index past
//! the end of an array is an error. Whether the path names a field of the scenario format is
//! decided by the scenario's own validation, which rejects unknown fields.

use std::fmt;

use toml::{Table, Value};

/// One step of a path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
    Every,
}

/// A parsed field path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldPath {
    text: String,
    steps: Vec<Step>,
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl FieldPath {
    /// Parses `text`; the error says what is wrong with it.
    ///
    /// ```
    /// use gvcover_runner::sweep::FieldPath;
    /// assert!(FieldPath::parse("agents[*].half_fov_deg").is_ok());
    /// assert!(FieldPath::parse("agents[x]").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut steps = Vec::new();
        if text.is_empty() {
            return Err("is empty: give a dotted path such as control.gains.zoom".into());
        }
        for part in text.split('.') {
            let (key, mut rest) = part.find('[').map_or((part, ""), |k| part.split_at(k));
            if key.is_empty()
                || !key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(format!(
                    "{part:?} is not a key: keys are letters, digits, '_' and '-', separated by dots"
                ));
            }
            steps.push(Step::Key(key.to_owned()));
            while !rest.is_empty() {
                if !rest.starts_with('[') {
                    return Err(format!("{part:?}: expected '[' after the key or index"));
                }
                let Some(close) = rest.find(']') else {
                    return Err(format!("{part:?}: '[' without its ']'"));
                };
                let inner = &rest[1..close];
                steps.push(if inner == "*" {
                    Step::Every
                } else {
                    match inner.parse::<usize>() {
                        Ok(k) => Step::Index(k),
                        Err(_) => {
                            return Err(format!(
                                "{part:?}: an index is a whole number from 0 or *, got {inner:?}"
                            ));
                        }
                    }
                });
                rest = &rest[close + 1..];
            }
        }
        Ok(Self {
            text: text.to_owned(),
            steps,
        })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// Whether a concrete field path (`agents[3].half_fov_deg`, as a scenario problem names it)
    /// lies at, under or above this path (`[*]` matching every index).
    pub fn concerns(&self, concrete: &str) -> bool {
        let Ok(other) = FieldPath::parse(concrete) else {
            return false;
        };
        self.steps
            .iter()
            .zip(&other.steps)
            .all(|(a, b)| match (a, b) {
                (Step::Every, Step::Index(_) | Step::Every) => true,
                _ => a == b,
            })
    }

    /// Writes `value` at this path in `doc` (module docs).
    pub fn set(&self, doc: &mut Table, value: &Value) -> Result<(), String> {
        let Some((Step::Key(first), rest)) = self.steps.split_first() else {
            return Err("must start with a key".into());
        };
        set_in_table(doc, first, rest, value, first)
    }
}

fn set_in_table(
    table: &mut Table,
    key: &str,
    rest: &[Step],
    value: &Value,
    at: &str,
) -> Result<(), String> {
    if rest.is_empty() {
        table.insert(key.to_owned(), value.clone());
        return Ok(());
    }
    if !table.contains_key(key) {
        if matches!(rest.first(), Some(Step::Key(_))) {
            table.insert(key.to_owned(), Value::Table(Table::new()));
        } else {
            return Err(format!(
                "{at} is not in the base scenario, so it has no elements to index"
            ));
        }
    }
    match table.get_mut(key) {
        Some(v) => set_in_value(v, rest, value, at),
        None => Err(format!("{at} is not in the base scenario")),
    }
}

fn set_in_value(target: &mut Value, steps: &[Step], value: &Value, at: &str) -> Result<(), String> {
    let Some((step, rest)) = steps.split_first() else {
        *target = value.clone();
        return Ok(());
    };
    match (step, target) {
        (Step::Key(k), Value::Table(t)) => set_in_table(t, k, rest, value, &format!("{at}.{k}")),
        (Step::Index(i), Value::Array(a)) => {
            let n = a.len();
            match a.get_mut(*i) {
                Some(v) => set_in_value(v, rest, value, &format!("{at}[{i}]")),
                None => Err(format!(
                    "{at}[{i}]: the base scenario's {at} has {n} element{}",
                    if n == 1 { "" } else { "s" }
                )),
            }
        }
        (Step::Every, Value::Array(a)) => {
            if a.is_empty() {
                return Err(format!("{at}[*]: the base scenario's {at} is empty"));
            }
            for (i, v) in a.iter_mut().enumerate() {
                set_in_value(v, rest, value, &format!("{at}[{i}]"))?;
            }
            Ok(())
        }
        (Step::Key(k), other) => Err(format!(
            "{at} is {}, not a table, so it has no field {k:?}",
            kind(other)
        )),
        (_, other) => Err(format!(
            "{at} is {}, not an array, so it cannot be indexed",
            kind(other)
        )),
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) | Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Table {
        toml::from_str(
            "name = \"x\"\n[control.gains]\nzoom = 1.0\n[[agents]]\nposition = [1, 2, 3]\n[[agents]]\nposition = [4, 5, 6]\n",
        )
        .unwrap()
    }

    #[test]
    fn every_index_sets_all_agents() {
        let mut d = doc();
        let p = FieldPath::parse("agents[*].half_fov_deg").unwrap();
        p.set(&mut d, &Value::Float(30.0)).unwrap();
        let agents = d["agents"].as_array().unwrap();
        assert_eq!(agents.len(), 2);
        for a in agents {
            assert_eq!(a["half_fov_deg"].as_float(), Some(30.0));
        }
    }

    #[test]
    fn one_index_sets_one_element() {
        let mut d = doc();
        FieldPath::parse("agents[1].position[2]")
            .unwrap()
            .set(&mut d, &Value::Float(0.5))
            .unwrap();
        assert_eq!(d["agents"][1]["position"][2].as_float(), Some(0.5));
        assert_eq!(d["agents"][0]["position"][2].as_integer(), Some(3));
    }

    #[test]
    fn missing_tables_are_created_missing_elements_are_not() {
        let mut d = doc();
        FieldPath::parse("control.monotone")
            .unwrap()
            .set(&mut d, &Value::Boolean(true))
            .unwrap();
        FieldPath::parse("vehicle.gains.position")
            .unwrap()
            .set(&mut d, &Value::Float(2.0))
            .unwrap();
        assert_eq!(d["vehicle"]["gains"]["position"].as_float(), Some(2.0));
        let e = FieldPath::parse("agents[2].pan_deg")
            .unwrap()
            .set(&mut d, &Value::Float(1.0))
            .unwrap_err();
        assert_eq!(e, "agents[2]: the base scenario's agents has 2 elements");
        let e = FieldPath::parse("name.first")
            .unwrap()
            .set(&mut d, &Value::Float(1.0))
            .unwrap_err();
        assert!(e.contains("not a table"), "{e}");
    }

    #[test]
    fn malformed_paths_are_refused() {
        for bad in ["", "a..b", "a[", "a[-1]", "a[x]", "a b", "[0]", "a]0["] {
            assert!(FieldPath::parse(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn concerns_matches_wildcards_and_prefixes() {
        let p = FieldPath::parse("agents[*].half_fov_deg").unwrap();
        assert!(p.concerns("agents[3].half_fov_deg"));
        assert!(p.concerns("agents[3]"));
        assert!(!p.concerns("agents[3].pan_deg"));
        assert!(!p.concerns("control"));
    }
}
