//! `quatcopter scenarios`: the built-in scenarios.

use std::process::ExitCode;

use quatcopter_files::source::{Source, SourceError};

use crate::builtin::{self, SCENARIOS};
use crate::error::CliError;

pub fn scenarios(print: Option<&str>) -> Result<ExitCode, CliError> {
    if let Some(name) = print {
        // Built-ins only: a file of the same name is not printed instead.
        let source = Source::builtin(name).ok_or_else(|| {
            CliError::from(SourceError::NotFound {
                arg: name.to_owned(),
                builtins: builtin::names().collect::<Vec<_>>().join(", "),
            })
        })?;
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
