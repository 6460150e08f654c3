//! Command-line arguments.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

const AFTER_HELP: &str = "\
Getting started:
  quatcopter scenarios                       list the built-in scenarios
  quatcopter run paper-circle                fly the paper's circle (built-in)
  quatcopter run scenarios/paper-loop.toml   fly a scenario file
  quatcopter check my.toml                   validate a file, print every default
  quatcopter sweep paper-circle --runs 100   a Monte Carlo study on every core
  quatcopter scheme paper-circle-scheme      print and draw a block-diagram controller

SCENARIO is a path or a built-in name: a path that exists (a file, a folder,
a link) is always read as the scenario, and an error reading it is reported;
the built-in of that name is used only when nothing exists at that path.
Scenario files are read up to 10 MB.

A run writes four files into runs/<scenario>/ (or --out DIR): log.csv,
summary.json, scenario.toml and replay.html (and the figures in plots/ with
--plots, log.ulg and log.mcap with --format ulog,mcap). The folder is replaced whole when the run is complete, so it
always holds one run; a folder holding other files is refused.

Exit codes: 0 ok, 1 bad input or I/O error, 2 usage error,
3 the run went non-finite or diverged, 4 it crashed on the ground (the output
is still written in both cases).";

/// A quadcopter simulator: unit-quaternion attitude, voltage-driven motors,
/// the feedback-linearization cascade of the paper, flips included.
#[derive(Debug, Parser)]
#[command(name = "quatcopter", version, about, after_help = AFTER_HELP, arg_required_else_help = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: CliCommand,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum CliCommand {
    /// Run a scenario and write its folder: log.csv, summary.json,
    /// scenario.toml and replay.html.
    Run {
        /// A scenario file, or the name of a built-in scenario (see SCENARIO
        /// below).
        scenario: String,
        /// Output folder (default: `runs/NAME`, NAME the scenario's).
        #[arg(long, help = "Output folder [default: runs/<scenario name>]")]
        out: Option<PathBuf>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Also write the figures (PNG and SVG) into DIR/plots.
        #[arg(long)]
        plots: bool,
        /// Formats of the log: csv (log.csv, always written), ulog (log.ulg,
        /// PX4's), mcap (log.mcap, for Foxglove); several with commas or
        /// repeated. See docs/files.md.
        #[arg(long, value_name = "FORMAT", value_delimiter = ',', default_value = "csv", value_parser = parse_format)]
        format: Vec<quatcopter_files::formats::Format>,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Write a run's log in another format (ulog: log.ulg for PX4's tools,
    /// mcap: log.mcap for Foxglove) from its folder, the same file `run
    /// --format` writes.
    Export {
        /// A folder written by `quatcopter run` (its log.csv, scenario.toml
        /// and summary.json are read).
        run_dir: PathBuf,
        /// ulog or mcap; several with commas or repeated.
        #[arg(long, value_name = "FORMAT", value_delimiter = ',', required = true, value_parser = parse_format)]
        to: Vec<quatcopter_files::formats::Format>,
    },
    /// Draw the figures of a run (PNG and SVG) from its log.csv.
    Plot {
        /// A folder written by `quatcopter run`.
        run_dir: PathBuf,
        /// Where to write the figures [default: RUN_DIR/plots].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate a scenario and print it with every default filled in.
    Check {
        /// A scenario file, or the name of a built-in scenario (see SCENARIO
        /// below).
        scenario: String,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Fly a scenario many times (seeds, and parameters drawn from ranges) on
    /// every core; write a table and its statistics.
    Sweep(crate::commands::SweepArgs),
    /// Print a scenario's block-diagram scheme and draw it (scheme.dot for
    /// Graphviz, scheme.md with a Mermaid diagram).
    Scheme {
        /// A scenario file or a built-in name (a preset cascade is drawn as
        /// the scheme that computes the same).
        scenario: String,
        /// Output folder (default: `runs/NAME`, NAME the scenario's).
        #[arg(long, help = "Output folder [default: runs/<scenario name>]")]
        out: Option<PathBuf>,
    },
    /// Measure how fast the simulator runs on this machine.
    Bench {
        /// Print one JSON object (keys documented in `commands/bench.rs`).
        #[arg(long)]
        json: bool,
        /// Also run this built plain-kernel binary (`shared/bench/plain-kernel`,
        /// the bar for one vehicle) interleaved with one vehicle's
        /// `Simulation::run`, and print the ratio.
        #[arg(long, value_name = "PATH")]
        plain_kernel: Option<PathBuf>,
    },
    /// Fly a MAVLink vehicle that ground stations and MAVSDK / pymavlink
    /// scripts written for PX4 connect to (see docs/mavlink.md).
    #[cfg(feature = "mavlink")]
    Mavlink(crate::commands::mavlink::MavlinkArgs),
    /// Fly a MAVLink vehicle that ground stations and MAVSDK / pymavlink
    /// scripts written for PX4 connect to (docs/mavlink.md). Not in this
    /// build (`--no-default-features`): rebuild with the default features.
    #[cfg(not(feature = "mavlink"))]
    Mavlink {
        /// The command's arguments (docs/mavlink.md).
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        args: Vec<String>,
    },
    /// List the built-in scenarios (or print one with --print NAME).
    Scenarios {
        /// Print this built-in scenario's file.
        #[arg(long)]
        print: Option<String>,
    },
    /// Fly a scenario live in the browser: a local web server with the 3-D
    /// view, charts and controls, and a JSON API (docs/live-api.md).
    Serve {
        /// A scenario file or built-in name [default: paper-circle]; a folder
        /// here is one of the SCENARIO_DIRs.
        scenario: Option<String>,
        /// Folders whose .toml files the page's scenario picker offers.
        #[arg(value_name = "SCENARIO_DIR")]
        folders: Vec<PathBuf>,
        /// Port to listen on (0: any free one; the URL printed says which).
        #[arg(long, default_value_t = 8080)]
        port: u16,
        #[command(flatten)]
        pacing: crate::pacing::PacingArgs,
        /// Address to listen on [default: 127.0.0.1, this machine only].
        #[arg(long, default_value = "127.0.0.1")]
        bind: std::net::IpAddr,
        /// Also a MAVLink vehicle on this endpoint (udpout://, udpin://,
        /// tcpin://; repeatable): ground stations and the page fly the same
        /// vehicle.
        #[arg(long, value_name = "ENDPOINT")]
        mavlink: Vec<String>,
    },
}

/// A `--format` / `--to` value (the error lists the valid ones).
fn parse_format(s: &str) -> Result<quatcopter_files::formats::Format, String> {
    s.parse()
        .map_err(|e: quatcopter_files::formats::UnknownFormat| e.to_string())
}

/// How much work a scenario may ask for (`quatcopter_scenario::Limits`; the
/// defaults are docs/scenario.md's). A run that legitimately needs more raises
/// the limit it hits: the error names the flag.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct LimitArgs {
    /// The largest scenario file read, bytes.
    #[arg(long, value_name = "BYTES", default_value_t = quatcopter_scenario::Limits::TEXT_BYTES)]
    pub max_file_size: usize,
    /// The most physics steps a run may take (sim.duration / sim.dt).
    #[arg(long, value_name = "N", default_value_t = quatcopter_scenario::Limits::STEPS)]
    pub max_steps: u64,
    /// The most rows log.csv may hold (sim.duration x sim.log_rate + 1).
    #[arg(long, value_name = "N", default_value_t = quatcopter_scenario::Limits::LOG_ROWS)]
    pub max_log_rows: u64,
    /// The most blocks a [controller.scheme] may have.
    #[arg(long, value_name = "N", default_value_t = quatcopter_scenario::Limits::SCHEME_BLOCKS)]
    pub max_blocks: usize,
    /// The most waypoints a waypoints trajectory may have.
    #[arg(long, value_name = "N", default_value_t = quatcopter_scenario::Limits::WAYPOINTS)]
    pub max_waypoints: usize,
}

impl From<LimitArgs> for quatcopter_scenario::Limits {
    fn from(a: LimitArgs) -> Self {
        Self {
            text_bytes: a.max_file_size,
            steps: a.max_steps,
            log_rows: a.max_log_rows,
            scheme_blocks: a.max_blocks,
            waypoints: a.max_waypoints,
        }
    }
}
