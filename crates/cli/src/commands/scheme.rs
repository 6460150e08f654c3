//! `quatcopter scheme`: show a scenario's block diagram.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::error::CliError;
use crate::output::diagram;
use crate::output::write_atomic;

pub fn scheme(scenario: &str, out: Option<&Path>) -> Result<ExitCode, CliError> {
    let source = super::load(scenario)?;
    let s = quatcopter_scenario::parse(&source.text, &source.label)?;
    let Some(scheme) = s.simulation.controller.scheme() else {
        return Err(CliError::NotAScheme(format!(
            "{}: the controller is the preset cascade, not a scheme; \
             `quatcopter scheme paper-circle-scheme` shows the same cascade drawn as blocks",
            source.label
        )));
    };
    let dir: PathBuf = out.map_or_else(|| Path::new("runs").join(&source.name), Path::to_path_buf);
    std::fs::create_dir_all(&dir).map_err(CliError::write(&dir))?;
    let title = format!("{} ({} blocks)", source.name, scheme.blocks().len());
    write_atomic(&dir, "scheme.dot", diagram::dot(scheme, &title).as_bytes())?;
    let md = format!(
        "# {title}\n\nDrawn by `quatcopter scheme {}`.\n\n```mermaid\n{}```\n",
        source.name,
        diagram::mermaid(scheme)
    );
    write_atomic(&dir, "scheme.md", md.as_bytes())?;
    println!(
        "{}: a scheme of {} blocks, in evaluation order:",
        source.label,
        scheme.blocks().len()
    );
    print!("{}", diagram::text(scheme));
    println!(
        "wrote scheme.dot (Graphviz) and scheme.md (Mermaid) in {}",
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}
