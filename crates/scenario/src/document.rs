//! The TOML text: read into a table, with syntax errors said in words, and
//! each key path's place in the text.

use toml::de::{DeTable, DeValue};

use crate::error::ScenarioError;
use crate::limits::{Limit, Limits};
use crate::trace::Node;

/// The text as a table, or the syntax error at its line (said in the
/// words of the format `schema`: what a key takes). The text must not be
/// longer than `limits.text_bytes`.
pub(crate) fn read(
    text: &str,
    file: &str,
    limits: &Limits,
    schema: &Node,
) -> Result<toml::Table, ScenarioError> {
    if text.len() > limits.text_bytes {
        return Err(ScenarioError::at(
            None,
            file,
            None,
            None,
            format!(
                "the scenario is {} bytes, above the limit of {} bytes ({})",
                text.len(),
                limits.text_bytes,
                Limit::TextBytes.hint()
            ),
        )
        .over(Limit::TextBytes));
    }
    let syntax = |e: toml::de::Error| {
        let message = explain(text, e.span(), e.message(), schema);
        let (key, message) = message;
        ScenarioError::at(Some(text), file, key, e.span(), message)
    };
    DeTable::parse(text).map_err(syntax)?;
    toml::from_str::<toml::Table>(text).map_err(syntax)
}

/// A syntax error in words: a missing value says what the key takes, a
/// duplicate key names the key and the line of its first definition.
fn explain(
    text: &str,
    span: Option<core::ops::Range<usize>>,
    message: &str,
    schema: &Node,
) -> (Option<String>, String) {
    let Some(span) = span else {
        return (None, message.to_owned());
    };
    let line_start = text[..text.floor_char_boundary(span.start.min(text.len()))]
        .rfind('\n')
        .map_or(0, |i| i + 1);
    let line = text[line_start..].split('\n').next().unwrap_or("");
    let here = Context::at(text, line_start);
    if message.starts_with("string values must be quoted") {
        let Some((key, value)) = line.split_once('=') else {
            return (None, message.to_owned());
        };
        let key = key.trim();
        let path = here.path(key);
        let expected = expected(schema, &path, &here.kind);
        let value = value.split('#').next().unwrap_or("").trim();
        if value.is_empty() {
            return (
                Some(path),
                format!("missing value after `{key} =`: expected {expected}"),
            );
        }
        let word = value.split([',', ']', '}', ' ']).next().unwrap_or(value);
        return (
            Some(path),
            format!(
                "`{word}` is not a value: expected {expected} (text goes in quotes: \"{word}\")"
            ),
        );
    }
    if message.starts_with("duplicate key") {
        let name = text
            .get(span.clone())
            .unwrap_or("")
            .trim_matches(['"', '\''])
            .to_owned();
        if line.trim_start().starts_with('[') {
            let path = name_of_header(line).unwrap_or(name);
            let first = first_header(text, &path, line_start);
            return (
                Some(path.clone()),
                match first {
                    Some(l) => format!(
                        "duplicate table [{path}]: it is already opened on line {l} (give each table once)"
                    ),
                    None => format!("duplicate table [{path}] (give each table once)"),
                },
            );
        }
        let (path, first) = match element(text, line_start) {
            // In an inline table of an array: the first is on the same line.
            Some((array, i)) => {
                let before = &text[line_start..span.start.max(line_start)];
                (
                    here.path(&format!("{array}[{i}].{name}")),
                    defines(before, &name).then(|| line_number(text, line_start)),
                )
            }
            None => (
                here.path(&name),
                first_key(text, &here.header, &name, line_start, span.start),
            ),
        };
        return (
            Some(path),
            match first {
                Some(l) => format!(
                    "duplicate key `{name}`: it is already set on line {l} (give each key once)"
                ),
                None => format!("duplicate key `{name}` (give each key once)"),
            },
        );
    }
    (None, message.to_owned())
}

/// For a line that is an inline table of a multi-line array
/// (`points = [` ... `  { time = 1.0, ... },`): the array's key and the
/// element's index.
fn element(text: &str, line_start: usize) -> Option<(String, usize)> {
    let mut open: Option<(String, usize)> = None;
    let mut depth = 0_i32;
    for l in lines(text).take_while(|l| l.offset <= line_start) {
        let code = l.text.split('#').next().unwrap_or("");
        if l.header {
            open = None;
            depth = 0;
            continue;
        }
        if depth == 0 {
            open = code.split_once('=').and_then(|(k, v)| {
                v.trim_start()
                    .starts_with('[')
                    .then(|| (k.trim().to_owned(), 0))
            });
            depth = 0;
        } else if code.trim_start().starts_with('{')
            && let Some((_, n)) = &mut open
        {
            if l.offset == line_start {
                return open;
            }
            *n += 1;
        }
        depth += code.matches('[').count() as i32 - code.matches(']').count() as i32;
        if depth <= 0 {
            depth = 0;
            open = None;
        }
    }
    None
}

/// 1-based line of byte `offset`.
fn line_number(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// What the key at `path` takes, in words.
fn expected(schema: &Node, path: &str, kind: &Option<String>) -> String {
    schema
        .find(path, kind.as_deref())
        .map_or_else(|| "a value".to_owned(), |n| n.shape.describe())
}

/// The table a line of the text is in.
struct Context {
    /// `vehicle.motor`, or empty at the top.
    header: String,
    /// The `kind` of `[trajectory]`, when the line is in it.
    kind: Option<String>,
}

impl Context {
    /// The table of the line starting at byte `line_start`.
    fn at(text: &str, line_start: usize) -> Self {
        let header = lines(text)
            .take_while(|l| l.offset < line_start)
            .last()
            .map(|l| l.table)
            .unwrap_or_default();
        let kind = header
            .starts_with("trajectory")
            .then(|| kind_of_trajectory(text))
            .flatten();
        Self { header, kind }
    }

    /// `key` (as written, maybe dotted) in this table.
    fn path(&self, key: &str) -> String {
        let key: String = key
            .split('.')
            .map(|k| k.trim().trim_matches(['"', '\'']))
            .collect::<Vec<_>>()
            .join(".");
        if self.header.is_empty() {
            key
        } else {
            format!("{}.{key}", self.header)
        }
    }
}

/// A line of the text and the table it is in.
struct Line<'a> {
    index: usize,
    offset: usize,
    text: &'a str,
    /// `vehicle.motor`; the `i`-th `[[wind.gust]]` is `wind.gust[i]`.
    table: String,
    header: bool,
}

/// Every line, with its table.
fn lines(text: &str) -> impl Iterator<Item = Line<'_>> {
    let mut table = String::new();
    let mut counts = std::collections::HashMap::<String, usize>::new();
    let mut offset = 0;
    text.split('\n').enumerate().map(move |(index, line)| {
        let header = name_of_header(line);
        if let Some(name) = &header {
            table = if line.trim_start().starts_with("[[") {
                let n = counts.entry(name.clone()).or_insert(0);
                *n += 1;
                format!("{name}[{}]", *n - 1)
            } else {
                name.clone()
            };
        }
        let l = Line {
            index,
            offset,
            text: line,
            table: table.clone(),
            header: header.is_some(),
        };
        offset += line.len() + 1;
        l
    })
}

/// `vehicle.motor` for a line `[vehicle.motor]` or `[[wind.gust]]`.
fn name_of_header(line: &str) -> Option<String> {
    let l = line.split('#').next()?.trim();
    let inner = l.strip_prefix('[')?.strip_suffix(']')?;
    let inner = inner
        .strip_prefix('[')
        .and_then(|i| i.strip_suffix(']'))
        .unwrap_or(inner);
    let ok = !inner.is_empty()
        && inner
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | ' ' | '"' | '\''));
    ok.then(|| {
        inner
            .split('.')
            .map(|k| k.trim().trim_matches(['"', '\'']))
            .collect::<Vec<_>>()
            .join(".")
    })
}

/// The `kind = "..."` of `[trajectory]`, if the text says.
fn kind_of_trajectory(text: &str) -> Option<String> {
    let mut inside = false;
    for line in text.lines() {
        if let Some(h) = name_of_header(line) {
            inside = h == "trajectory";
        } else if inside
            && let Some((k, v)) = line.split_once('=')
            && k.trim() == "kind"
        {
            let v = v.split('#').next()?.trim().trim_matches(['"', '\'']);
            return Some(v.to_owned());
        }
    }
    None
}

/// 1-based line of the first header `[path]` before byte `before`.
fn first_header(text: &str, path: &str, before: usize) -> Option<usize> {
    lines(text)
        .take_while(|l| l.offset < before)
        .find(|l| l.header && name_of_header(l.text).as_deref() == Some(path))
        .map(|l| l.index + 1)
}

/// 1-based line of the first `key =` of table `header` before byte `at`
/// (on an earlier line, or earlier on the same line in an inline table).
fn first_key(text: &str, header: &str, key: &str, line_start: usize, at: usize) -> Option<usize> {
    lines(text)
        .take_while(|l| l.offset <= line_start)
        .filter(|l| !l.header && l.table == header)
        .find(|l| {
            let end = if l.offset == line_start {
                at - line_start
            } else {
                l.text.len()
            };
            defines(
                &l.text[..l.text.floor_char_boundary(end.min(l.text.len()))],
                key,
            )
        })
        .map(|l| l.index + 1)
}

/// Whether `line` sets `key` (at its start, or inside an inline table).
fn defines(line: &str, key: &str) -> bool {
    let mut rest = line;
    while let Some(i) = rest.find(key) {
        let before = rest[..i].trim_end();
        let after = rest[i + key.len()..].trim_start();
        let starts = before.is_empty()
            || before.ends_with('{')
            || before.ends_with(',')
            || before.ends_with('.');
        if starts && (after.starts_with('=') || after.starts_with('.')) {
            return true;
        }
        rest = &rest[i + key.len()..];
    }
    false
}

/// The byte span of the value at `path` (`vehicle.mass`,
/// `trajectory.points[1].time`), or of the deepest table on the way that
/// exists (so a missing key points at its table).
pub(crate) fn span_of(text: &str, path: &str) -> Option<core::ops::Range<usize>> {
    let root = DeTable::parse(text).ok()?;
    let mut span = None;
    let mut table = Some(root.get_ref());
    let mut value: Option<&DeValue<'_>> = None;
    for segment in segments(path) {
        let next = match (&segment, table, value) {
            (Segment::Key(k), Some(t), _) => t.get(*k),
            (Segment::Index(i), _, Some(v)) => v.get(*i),
            _ => None,
        };
        let Some(next) = next else { break };
        span = Some(next.span());
        value = Some(next.get_ref());
        table = next.get_ref().as_table();
    }
    span
}

enum Segment<'a> {
    Key(&'a str),
    Index(usize),
}

/// `a.b[2].c` → `a`, `b`, `2`, `c`.
fn segments(path: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        if let Some(open) = rest.find('[') {
            if open > 0 {
                out.push(Segment::Key(&rest[..open]));
            }
            rest = &rest[open..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let Some(close) = stripped.find(']') else {
                    break;
                };
                if let Ok(i) = stripped[..close].parse() {
                    out.push(Segment::Index(i));
                }
                rest = &stripped[close + 1..];
            }
        } else if !rest.is_empty() {
            out.push(Segment::Key(rest));
        }
    }
    out
}
