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
Scenario files are read up to 4 MiB.

A run writes log.csv, summary.json and replay.html into runs/<scenario>/
(or --out DIR). Exit codes: 0 ok, 1 bad input or I/O error, 2 usage error,
3 the run went non-finite or diverged, 4 it crashed on the ground (the output
is still written in both cases).";

/// A quadcopter simulator: unit-quaternion attitude, voltage-driven motors,
/// the feedback-linearization cascade of the paper, flips included.
#[derive(Debug, Parser)]
#[command(name = "quatcopter", version, about, after_help = AFTER_HELP, arg_required_else_help = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario and write its log, summary and replay.
    Run {
        /// A scenario file, or the name of a built-in scenario (see SCENARIO
        /// below).
        scenario: String,
        /// Output folder [default: runs/<scenario name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Also write the figures (PNG and SVG) into DIR/plots.
        #[arg(long)]
        plots: bool,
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
        /// Output folder [default: runs/<scenario name>].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Measure how fast the simulator runs on this machine.
    Bench {
        /// Print one JSON object (keys documented in `commands/bench.rs`).
        #[arg(long)]
        json: bool,
    },
    /// List the built-in scenarios (or print one with --print NAME).
    Scenarios {
        /// Print this built-in scenario's file.
        #[arg(long)]
        print: Option<String>,
    },
}
