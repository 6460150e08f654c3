//! From the file's table to the raw (serde) structs: unknown keys named
//! with the closest valid one, numbers checked against the plausible
//! range, and serde's messages said in words ("a number", not "f64").

use serde::de::DeserializeOwned;
use toml::{Table, Value};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::number::short;
use crate::trace::{Node, Shape};

/// The largest magnitude any number of a scenario may have, in its SI
/// unit. Quadcopter parameters, positions, times and gains are far below;
/// with every input under it, what the simulation derives from them
/// (weights, hover speeds, the controller's commands at any error a run
/// reaches before it stops as diverged) stays finite. Whole numbers (the
/// seed, a block's `size`) and thresholds (`sim.divergence_distance`) are
/// not bounded by it.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// Thresholds, not quantities the simulation computes with: any finite
/// value is meaningful (a divergence distance of 1e300 m never stops a run).
const THRESHOLDS: &[&str] = &["sim.divergence_distance"];

/// The top-level tables of `schema`, for messages.
fn top_level(schema: &Node) -> String {
    let keys: Vec<String> = schema.keys(None).iter().map(|k| format!("[{k}]")).collect();
    keys.join(", ")
}

/// Checks every key of `table` against the format before anything is read:
/// an unknown key (a typo) is named with its table, the closest valid key
/// and the list of valid ones; a number beyond [`MAX_MAGNITUDE`] is named
/// with its key.
pub(crate) fn check_keys(table: &Table, cx: &Ctx<'_>) -> Result<(), ScenarioError> {
    check_table(table, cx.schema, "", None, cx)
}

fn check_table(
    table: &Table,
    node: &Node,
    path: &str,
    kind: Option<&str>,
    cx: &Ctx<'_>,
) -> Result<(), ScenarioError> {
    let kind = match &node.shape {
        Shape::Kinds(kinds) => match table.get("kind").and_then(Value::as_str) {
            Some(k) if kinds.iter().any(|(n, _)| *n == k) => Some(k),
            // A missing or unknown kind is reported by the trajectory reader.
            _ => return Ok(()),
        },
        _ => kind,
    };
    let valid = node.keys(kind);
    for (key, value) in table {
        let full = join(path, key);
        let Some(child) = node.find(key, kind) else {
            return Err(unknown(key, path, kind, &valid, cx, &full));
        };
        check_value(value, child, &full, kind, cx)?;
    }
    Ok(())
}

fn check_value(
    value: &Value,
    node: &Node,
    path: &str,
    kind: Option<&str>,
    cx: &Ctx<'_>,
) -> Result<(), ScenarioError> {
    match (value, &node.shape) {
        (Value::Table(t), Shape::Table(_) | Shape::Kinds(_)) => {
            check_table(t, node, path, kind, cx)
        }
        (Value::Array(items), Shape::List(element)) if matches!(element.shape, Shape::Table(_)) => {
            for (i, item) in items.iter().enumerate() {
                check_value(item, element, &format!("{path}[{i}]"), kind, cx)?;
            }
            Ok(())
        }
        (_, Shape::Integer) => Ok(()),
        _ if THRESHOLDS.contains(&path) => Ok(()),
        _ => magnitude(value, path, cx),
    }
}

/// Numbers in `value` (arrays and free tables included) are within
/// [`MAX_MAGNITUDE`]; non-finite ones are left to each key's own check.
fn magnitude(value: &Value, path: &str, cx: &Ctx<'_>) -> Result<(), ScenarioError> {
    let x = match value {
        Value::Float(x) => *x,
        #[allow(clippy::cast_precision_loss)]
        Value::Integer(i) => *i as f64,
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                magnitude(item, &format!("{path}[{i}]"), cx)?;
            }
            return Ok(());
        }
        Value::Table(t) => {
            for (k, item) in t {
                magnitude(item, &join(path, k), cx)?;
            }
            return Ok(());
        }
        _ => return Ok(()),
    };
    if x.is_finite() && x.abs() > MAX_MAGNITUDE {
        return Err(cx.error(
            path,
            format!(
                "{} is beyond any physical value here: numbers must be within ±{} (SI units) so that what the simulation derives from them stays finite",
                short(x),
                short(MAX_MAGNITUDE)
            ),
        ));
    }
    Ok(())
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

/// The error for an unknown `key` in the table at `path`.
fn unknown(
    key: &str,
    path: &str,
    kind: Option<&str>,
    valid: &[&'static str],
    cx: &Ctx<'_>,
    full: &str,
) -> ScenarioError {
    let closest = closest(key, valid.iter().copied());
    let elsewhere = || {
        cx.schema
            .leaves()
            .into_iter()
            .map(|(_, p)| p)
            .find(|p| p.rsplit('.').next() == Some(key) && p.contains('.'))
    };
    if path.is_empty() {
        let mut message = format!("unknown table [{key}]");
        if let Some(c) = closest {
            message.push_str(&format!("; did you mean [{c}]?"));
        } else if let Some(p) = elsewhere() {
            message.push_str(&format!("; `{key}` is a key of [{}]", parent(&p)));
        }
        message.push_str(&format!(
            " The top-level tables are {}.",
            top_level(cx.schema)
        ));
        return cx.error(full, message);
    }
    let table = match kind {
        Some(k) => format!("[{path}] (kind = \"{k}\")"),
        None => format!("[{}]", strip_indices(path)),
    };
    let mut message = format!("unknown key `{key}` in {table}");
    match (closest, elsewhere()) {
        (Some(c), _) => message.push_str(&format!("; did you mean `{c}`?")),
        (None, Some(p)) if parent(&p) != strip_indices(path) => {
            message.push_str(&format!("; `{key}` is a key of [{}]", parent(&p)));
        }
        _ => {}
    }
    message.push_str(&format!(" Its keys are: {}.", valid.join(", ")));
    cx.error(full, message)
}

fn parent(path: &str) -> &str {
    path.rsplit_once('.').map_or("", |(p, _)| p)
}

fn strip_indices(path: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in path.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

/// The candidate closest to `word`, if any is close enough to be a typo.
pub(crate) fn closest<'a>(
    word: &str,
    candidates: impl Iterator<Item = &'a str>,
) -> Option<&'a str> {
    candidates
        .map(|c| (strsim::normalized_damerau_levenshtein(word, c), c))
        .filter(|(score, c)| *score >= 0.6 || c.starts_with(word) || word.starts_with(c))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

/// Reads `value` as `T`; an error names the key (`prefix` + serde's path)
/// and says what the key takes.
pub(crate) fn value<T: DeserializeOwned>(
    value: Value,
    prefix: &str,
    kind: Option<&str>,
    cx: &Ctx<'_>,
) -> Result<T, ScenarioError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let key = match (prefix.is_empty(), path == ".") {
            (true, true) => String::new(),
            (true, false) => path,
            (false, true) => prefix.to_owned(),
            (false, false) => format!("{prefix}.{path}"),
        };
        let message = plain(e.inner().message(), &key, kind, cx.schema);
        cx.error(key, message)
    })
}

/// serde's message said in the words of the format `schema`.
fn plain(message: &str, key: &str, kind: Option<&str>, schema: &Node) -> String {
    let node = schema.find(key, kind);
    let expected = || node.map_or_else(|| "a value".to_owned(), |n| n.shape.describe());
    if let Some(rest) = message.strip_prefix("missing field `") {
        let field = rest.trim_end_matches('`');
        let child = schema.find(&join(key, field), kind);
        if key.is_empty() {
            return format!(
                "missing table [{field}] (a scenario needs [sim], [vehicle] and [trajectory])"
            );
        }
        return match child {
            Some(c) if matches!(c.shape, Shape::Table(_) | Shape::Map) => {
                format!("missing table [{}]", join(key, field))
            }
            Some(c) => format!("missing key `{field}` ({})", c.shape.describe()),
            None => format!("missing key `{field}`"),
        };
    }
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        let got = rest.split(", expected").next().unwrap_or(rest);
        return format!("expected {}, got {}", expected(), got_in_words(got));
    }
    if let Some(rest) = message.strip_prefix("invalid length ") {
        let n = rest.split(',').next().unwrap_or(rest);
        return format!("expected {}, got {n} values", expected());
    }
    if let Some(rest) = message.strip_prefix("invalid value: ") {
        let got = rest.split(", expected").next().unwrap_or(rest);
        let want = match node.map(|n| &n.shape) {
            Some(Shape::Integer) => "a whole number >= 0".to_owned(),
            _ => expected(),
        };
        return format!("expected {want}, got {}", got_in_words(got));
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        let got = rest.split('`').next().unwrap_or(rest);
        return format!("unknown value \"{got}\": expected {}", expected());
    }
    if let Some(rest) = message.strip_prefix("unknown field `") {
        let got = rest.split('`').next().unwrap_or(rest);
        return format!("unknown key `{got}`");
    }
    words(message)
}

/// `string "heavy"` → `"heavy" (text)`, `integer `3`` → `3`, ...
fn got_in_words(got: &str) -> String {
    let unquote = |s: &str| s.trim_matches('`').to_owned();
    if let Some(s) = got.strip_prefix("string ") {
        format!("the text {s}")
    } else if let Some(s) = got.strip_prefix("integer ") {
        format!("the whole number {}", unquote(s))
    } else if let Some(s) = got.strip_prefix("floating point ") {
        format!("the number {}", unquote(s))
    } else if let Some(s) = got.strip_prefix("boolean ") {
        unquote(s)
    } else {
        words(got)
    }
}

/// Rust's type names in a message replaced by the format's words.
pub(crate) fn words(message: &str) -> String {
    let mut m = message.to_owned();
    for (rust, plain) in [
        ("a sequence", "an array"),
        ("sequence", "an array"),
        ("a map", "a table"),
        ("map", "a table"),
        ("a boolean", "true or false"),
        ("unit value", "nothing"),
        ("f64", "a number"),
        ("f32", "a number"),
        ("u64", "a whole number >= 0"),
        ("usize", "a whole number >= 0"),
        ("i64", "a whole number"),
        ("variant", "value"),
        ("field", "key"),
    ] {
        m = replace_word(&m, rust, plain);
    }
    m
}

/// `text` with whole-word occurrences of `word` replaced.
fn replace_word(text: &str, word: &str, by: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find(word) {
        let before = rest[..i].chars().next_back();
        let after = rest[i + word.len()..].chars().next();
        let edge = |c: Option<char>| c.is_none_or(|c| !c.is_alphanumeric() && c != '_');
        out.push_str(&rest[..i]);
        if edge(before) && edge(after) {
            out.push_str(by);
        } else {
            out.push_str(word);
        }
        rest = &rest[i + word.len()..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rust_words_become_the_formats() {
        assert_eq!(
            words("invalid type: map, expected f64"),
            "invalid type: a table, expected a number"
        );
        assert_eq!(words("fields of f64s"), "fields of f64s");
        assert_eq!(
            closest("mas", ["mass", "arm", "motor"].into_iter()),
            Some("mass")
        );
        assert_eq!(
            closest("vehicles", ["sim", "vehicle"].into_iter()),
            Some("vehicle")
        );
        assert_eq!(closest("zzz", ["sim", "vehicle"].into_iter()), None);
    }
}
