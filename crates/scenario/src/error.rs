//! Errors that point at the place in the file.

use std::fmt;

/// Messages longer than this are cut in the middle (a cycle through
/// thousands of scheme blocks is not printed whole).
const MAX_MESSAGE_CHARS: usize = 480;

use crate::limits::Limit;

/// What is wrong with a scenario, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// The file (as the caller named it).
    pub file: String,
    /// The key path, e.g. `vehicle.mass` or `trajectory.points[2].time`.
    pub key: Option<String>,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
    /// What is wrong, and what would be valid.
    pub message: String,
    /// The limit the scenario is over, when that is what is wrong (the
    /// message then says how to raise it: [`Limit::hint`]).
    pub limit: Option<Limit>,
}

impl ScenarioError {
    /// An error about `key` (if any) at byte `span` of `text` (if known).
    /// Numbers in `message` are made short ([`crate::number::tidy`]) and a
    /// very long message is cut in the middle.
    pub(crate) fn at(
        text: Option<&str>,
        file: &str,
        key: Option<String>,
        span: Option<core::ops::Range<usize>>,
        message: impl Into<String>,
    ) -> Self {
        let (line, column) = match (text, span) {
            (Some(text), Some(s)) => {
                let (l, c) = line_column(text, s.start);
                (Some(l), Some(c))
            }
            _ => (None, None),
        };
        Self {
            file: file.to_owned(),
            key: key.filter(|k| !k.is_empty() && k != "."),
            line,
            column,
            message: shorten(&crate::number::tidy(&message.into())),
            limit: None,
        }
    }

    /// The same error, over `limit`.
    pub(crate) fn over(mut self, limit: Limit) -> Self {
        self.limit = Some(limit);
        self
    }

    /// The same error with the way to raise its limit in a front end's own
    /// words (`hint`: the command line's `` `--max-steps` raises it ``) in
    /// place of [`Limit::hint`]; any other error is returned as it is.
    ///
    /// ```
    /// let text = quatcopter_scenario::EXAMPLE.replace("duration = 1.0", "duration = 1e9");
    /// let e = quatcopter_scenario::parse(&text, "long.toml").unwrap_err();
    /// assert!(e.message.ends_with("(`Limits::steps` raises it)"), "{e}");
    /// let e = e.rehint(|l| format!("raise `{}`", l.field()));
    /// assert!(e.message.ends_with("(raise `steps`)"), "{e}");
    /// ```
    #[must_use]
    pub fn rehint(mut self, hint: impl Fn(Limit) -> String) -> Self {
        if let Some(l) = self.limit {
            self.message = self.message.replace(&l.hint(), &hint(l));
        }
        self
    }

    /// The same error with `context` before its message (`--vary ...: `).
    #[must_use]
    pub fn context(mut self, context: &str) -> Self {
        self.message = format!("{context}: {}", self.message);
        self
    }
}

/// `message`, its middle replaced by `…` when it is very long.
fn shorten(message: &str) -> String {
    let n = message.chars().count();
    if n <= MAX_MESSAGE_CHARS {
        return message.to_owned();
    }
    let head: String = message.chars().take(MAX_MESSAGE_CHARS * 2 / 3).collect();
    let tail: String = message.chars().skip(n - MAX_MESSAGE_CHARS / 4).collect();
    format!(
        "{head} … ({} characters cut) … {tail}",
        n - head.chars().count() - tail.chars().count()
    )
}

/// 1-based line and column (in characters) of byte `offset`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        write!(f, ": ")?;
        if let Some(k) = &self.key {
            write!(f, "`{k}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for ScenarioError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_very_long_message_is_cut_in_the_middle() {
        let long = format!("loop through {}: a cycle", "`b` → ".repeat(64_000));
        let e = ScenarioError::at(None, "f.toml", None, None, long);
        assert!(e.message.chars().count() < 600, "{}", e.message.len());
        assert!(e.message.starts_with("loop through `b` → "));
        assert!(e.message.ends_with(": a cycle"));
        assert!(e.message.contains("characters cut"));
    }
}
