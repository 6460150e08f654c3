//! `quatcopter scheme`: show a scenario's block diagram (a preset cascade
//! as the equivalent scheme of `quatcopter_core::scheme::preset`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use quatcopter_core::scheme::Scheme;
use quatcopter_core::scheme::preset::{References, cascade_spec};
use quatcopter_core::sim::Controller;

use crate::error::CliError;
use crate::output::diagram;
use crate::output::write_atomic;

pub fn scheme(scenario: &str, out: Option<&Path>) -> Result<ExitCode, CliError> {
    let source = super::load(scenario)?;
    let s = quatcopter_scenario::parse(&source.text, &source.label)?;
    let sim = s.simulation();
    let (scheme, note) = match &sim.controller() {
        Controller::Scheme(scheme) => ((**scheme).clone(), ""),
        Controller::Preset(cascade) => {
            let spec = cascade_spec(
                cascade.config(),
                sim.vehicle(),
                sim.environment(),
                References::PathsAndSchedules,
            );
            let scheme = Scheme::build(&spec).map_err(|e| {
                CliError::NotAScheme(format!("{}: the preset as a scheme: {e}", source.label))
            })?;
            let note = if cascade.config().limits.is_some() {
                " (the preset cascade drawn as a scheme, without its [controller.limits]: no block computes them yet)"
            } else {
                " (the preset cascade, drawn as the scheme that computes the same)"
            };
            (scheme, note)
        }
    };
    let scheme = &scheme;
    let dir: PathBuf = out.map_or_else(|| Path::new("runs").join(&source.name), Path::to_path_buf);
    quatcopter_files::folder::create(&dir)?;
    let title = format!("{} ({} blocks)", source.name, scheme.blocks().len());
    write_atomic(&dir, "scheme.dot", diagram::dot(scheme, &title).as_bytes())?;
    let md = format!(
        "# {title}\n\nDrawn by `quatcopter scheme {}`.\n\n```mermaid\n{}```\n",
        source.name,
        diagram::mermaid(scheme)
    );
    write_atomic(&dir, "scheme.md", md.as_bytes())?;
    println!(
        "{}: a scheme of {} blocks{note}, in evaluation order:",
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
