//! `quatcopter check`: validate and print the resolved scenario.

use std::process::ExitCode;

use crate::error::CliError;

pub fn check(scenario: &str, limits: &quatcopter_scenario::Limits) -> Result<ExitCode, CliError> {
    let (source, s) = super::parse(scenario, limits)?;
    let sim = s.simulation();
    let v = &sim.vehicle();
    let g = sim.environment().gravity();
    let clock = &sim.clock();
    let hover = v.hover_speed(g);
    let max = v.motor().max_speed();
    println!(
        "# {}: valid. Resolved scenario, every default filled in:\n",
        source.label
    );
    print!("{}", s.to_toml());
    println!("\n# Derived:");
    let motor = v.motor();
    if motor.thrust_curve().is_some() {
        println!(
            "#   motor time constants: rise {} s, fall {} s",
            motor.rise_time_constant(),
            motor.fall_time_constant()
        );
    } else {
        println!("#   motor time constant t_c = {} s", motor.time_constant());
    }
    println!(
        "#   hover command (steady, at the reference voltage) = {:.4}",
        v.hover_command(g)
    );
    println!(
        "#   hover rotor speed sqrt(m g / 4k) = {hover:.3} rad/s ({:.1}% of max {max} rad/s)",
        100.0 * hover / max
    );
    println!(
        "#   thrust-to-weight at max speed = {:.3}",
        (max / hover).powi(2)
    );
    println!(
        "#   {} physics steps of {} s; controller every {} step(s); a log row every {} step(s), {} rows",
        clock.steps(),
        clock.dt(),
        clock.control_every(),
        clock.log_every(),
        clock.log_rows()
    );
    Ok(ExitCode::SUCCESS)
}
