//! `quatcopter vehicles`: the preset vehicles (`vehicles/`, docs/vehicles.md).

use std::process::ExitCode;

use quatcopter_scenario::vehicle::{PRESETS, preset, preset_names};

use crate::error::CliError;

/// Gravity the listing's derived figures are computed in, m/s² (the
/// scenarios' default).
const GRAVITY: f64 = 9.81;

pub fn vehicles(print: Option<&str>) -> Result<ExitCode, CliError> {
    if let Some(name) = print {
        let p = preset(name).ok_or_else(|| {
            CliError::Usage(format!(
                "no preset vehicle named \"{name}\"; the presets are {}",
                preset_names()
            ))
        })?;
        print!("{}", p.text);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "Preset vehicles (fly one with `[vehicle] preset = \"NAME\"`, print one with `quatcopter vehicles --print NAME`; sources: docs/vehicles.md):"
    );
    let width = PRESETS.iter().map(|p| p.name.len()).max().unwrap_or(0);
    println!(
        "  {:<width$}  {:>8}  {:>7}  {:>5}  {:>13}  source",
        "name", "mass", "size", "T/W", "hover command"
    );
    for p in PRESETS {
        let v = p.vehicle(GRAVITY)?;
        let r = v.rotors();
        let size = 2.0 * r.lx().hypot(r.ly());
        let mass = v.mass();
        let mass = if mass < 0.1 {
            format!("{:.1} g", mass * 1000.0)
        } else {
            format!("{mass:.3} kg")
        };
        println!(
            "  {:<width$}  {mass:>8}  {:>5.0} mm  {:>5.2}  {:>13.3}  {}",
            p.name,
            size * 1000.0,
            v.thrust_to_weight(GRAVITY),
            v.hover_command(GRAVITY),
            p.source()
        );
    }
    println!(
        "\n  size: motor to motor across the diagonal; T/W and the hover command (U or u in [0, 1]) at g = {GRAVITY} m/s²."
    );
    Ok(ExitCode::SUCCESS)
}
