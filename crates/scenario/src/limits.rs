//! How much work a scenario may ask for.
//!
//! Checked when a scenario is validated, so that a run never starts work it
//! cannot finish (a `duration = 1e9` that would allocate 800 GB, a
//! `dt = 1e-9, duration = 1e6` that would run for years). Each limit has a
//! default that a caller can raise for a run that legitimately needs more
//! ([`Limits`], given to [`crate::parse_with`]; the command line sets them
//! with its `--max-*` flags). An error over a limit names it
//! ([`ScenarioError::limit`](crate::ScenarioError::limit), [`Limit`]).
//!
//! | limit | default | key named in the error |
//! |---|---|---|
//! | [`Limits::text_bytes`] | 10 000 000 bytes | – (the file) |
//! | [`Limits::steps`] | 100 000 000 physics steps | `sim.duration` |
//! | [`Limits::log_rows`] | 1 000 000 rows of log.csv | `sim.log_rate` |
//! | [`Limits::scheme_blocks`] | 1 000 blocks | `controller.scheme.block` |
//! | [`Limits::waypoints`] | 100 000 waypoints | `trajectory.points` |
//!
//! ```
//! use quatcopter_scenario::{Limits, parse_with};
//! let text = quatcopter_scenario::EXAMPLE.replace("duration = 1.0", "duration = 1e9");
//! let e = parse_with(&text, "long.toml", &Limits::default()).unwrap_err();
//! assert_eq!(e.key.as_deref(), Some("sim.duration"));
//! assert!(e.message.contains("limit of 100000000 steps"), "{e}");
//! let more = Limits { steps: 10_u64.pow(12), log_rows: 10_u64.pow(12), ..Limits::default() };
//! assert!(parse_with(&text, "long.toml", &more).is_ok());
//! ```

/// The most a scenario may ask for (see the module).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Bytes of scenario text [`crate::parse_with`] accepts.
    pub text_bytes: usize,
    /// Physics steps of a run (`sim.duration / sim.dt`).
    pub steps: u64,
    /// Rows of a complete run's log (`sim.duration · sim.log_rate + 1`).
    pub log_rows: u64,
    /// Blocks of a `[controller.scheme]`.
    pub scheme_blocks: usize,
    /// Waypoints of a `kind = "waypoints"` trajectory.
    pub waypoints: usize,
}

impl Limits {
    /// Default of [`Limits::text_bytes`].
    pub const TEXT_BYTES: usize = 10_000_000;
    /// Default of [`Limits::steps`].
    pub const STEPS: u64 = 100_000_000;
    /// Default of [`Limits::log_rows`].
    pub const LOG_ROWS: u64 = 1_000_000;
    /// Default of [`Limits::scheme_blocks`].
    pub const SCHEME_BLOCKS: usize = 1_000;
    /// Default of [`Limits::waypoints`].
    pub const WAYPOINTS: usize = 100_000;
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            text_bytes: Self::TEXT_BYTES,
            steps: Self::STEPS,
            log_rows: Self::LOG_ROWS,
            scheme_blocks: Self::SCHEME_BLOCKS,
            waypoints: Self::WAYPOINTS,
        }
    }
}

/// One of the [`Limits`], as an error over it names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// [`Limits::text_bytes`].
    TextBytes,
    /// [`Limits::steps`].
    Steps,
    /// [`Limits::log_rows`].
    LogRows,
    /// [`Limits::scheme_blocks`].
    SchemeBlocks,
    /// [`Limits::waypoints`].
    Waypoints,
}

impl Limit {
    /// Its field of [`Limits`]: `text_bytes`, `steps`, `log_rows`,
    /// `scheme_blocks`, `waypoints`.
    #[must_use]
    pub fn field(self) -> &'static str {
        match self {
            Self::TextBytes => "text_bytes",
            Self::Steps => "steps",
            Self::LogRows => "log_rows",
            Self::SchemeBlocks => "scheme_blocks",
            Self::Waypoints => "waypoints",
        }
    }

    /// How an error over it says the limit is raised: `` `Limits::steps`
    /// raises it ``. A front end says it in its own words
    /// ([`ScenarioError::rehint`](crate::ScenarioError::rehint)).
    #[must_use]
    pub fn hint(self) -> String {
        format!("`Limits::{}` raises it", self.field())
    }
}
