//! `quatcopter scenarios`: the built-in scenarios.

use std::process::ExitCode;

use crate::builtin::{self, SCENARIOS};
use crate::error::CliError;

pub fn scenarios(print: Option<&str>) -> Result<ExitCode, CliError> {
    if let Some(name) = print {
        let source = super::load(name)?;
        print!("{}", source.text);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "Built-in scenarios (run one with `quatcopter run NAME`, copy one with `quatcopter scenarios --print NAME > my.toml`):"
    );
    let width = SCENARIOS.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    for (name, text) in SCENARIOS {
        println!("  {name:<width$} {}", builtin::description(text));
    }
    Ok(ExitCode::SUCCESS)
}
