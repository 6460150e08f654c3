//! The one argument group of every command that flies a live world
//! (`serve`, `mavlink`): `--speed X | --fastest | --lockstep`, parsed here
//! once into the world's `Pacing`.

/// How a live world's clock runs (`serve`, `mavlink`): one argument group,
/// parsed here once for every command that flies live.
#[derive(Debug, Clone, Copy, clap::Args)]
#[group(multiple = false)]
pub struct PacingArgs {
    /// Simulated seconds per wall second, 0.1 to 10 (also `fastest` or
    /// `lockstep`) [default: 1, real time].
    #[arg(long, value_name = "X", value_parser = parse_speed)]
    pub speed: Option<Speed>,
    /// As fast as the machine computes.
    #[arg(long)]
    pub fastest: bool,
    /// Advance the clock only when a client asks (the JSON API's `step`;
    /// MAVLink's COMMAND_LONG MAV_CMD_USER_1, param1 = simulated seconds):
    /// for tests.
    #[arg(long)]
    pub lockstep: bool,
}

/// A `--speed`: a factor of real time, or one of the other pacings by name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// × real time (the world checks its range).
    Times(f64),
    /// `fastest` (or `max`).
    Fastest,
    /// `lockstep`.
    Lockstep,
}

/// Reads a `--speed`.
fn parse_speed(text: &str) -> Result<Speed, String> {
    match text {
        "fastest" | "max" => Ok(Speed::Fastest),
        "lockstep" => Ok(Speed::Lockstep),
        _ => match text.parse::<f64>() {
            Ok(s) if s.is_finite() => Ok(Speed::Times(s)),
            _ => Err(format!(
                "expected a number (× real time), `fastest` or `lockstep`, got `{text}`"
            )),
        },
    }
}

impl PacingArgs {
    /// The pacing the arguments ask for: `--fastest`, `--lockstep`, or
    /// real time × `--speed` (default 1).
    ///
    /// # Errors
    /// A speed outside the world's range (`quatcopter_world::SPEED_RANGE`),
    /// naming `--speed`.
    #[cfg(any(feature = "serve", feature = "mavlink"))]
    pub fn pacing(&self) -> Result<quatcopter_world::Pacing, crate::error::CliError> {
        use quatcopter_world::Pacing;
        let pacing = match (self.fastest, self.lockstep, self.speed) {
            (true, _, _) | (_, _, Some(Speed::Fastest)) => Pacing::Fastest,
            (_, true, _) | (_, _, Some(Speed::Lockstep)) => Pacing::Lockstep,
            (_, _, Some(Speed::Times(speed))) => Pacing::RealTime { speed },
            (false, false, None) => Pacing::REAL_TIME,
        };
        pacing
            .checked("speed", "speed")
            .map_err(|e| crate::error::CliError::Usage(format!("--speed: {}", e.message)))
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;

    #[derive(Debug, Parser)]
    struct Line {
        #[command(flatten)]
        pacing: PacingArgs,
    }

    fn parse(args: &[&str]) -> Result<PacingArgs, String> {
        Line::try_parse_from(std::iter::once("x").chain(args.iter().copied()))
            .map(|l| l.pacing)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn one_of_speed_fastest_lockstep_and_bad_speeds_say_so() {
        assert_eq!(
            parse(&["--speed", "2"]).unwrap().speed,
            Some(Speed::Times(2.0))
        );
        assert_eq!(
            parse(&["--speed", "max"]).unwrap().speed,
            Some(Speed::Fastest)
        );
        assert!(parse(&["--lockstep"]).unwrap().lockstep);
        let e = parse(&["--speed", "2", "--lockstep"]).unwrap_err();
        assert!(e.contains("cannot be used with"), "{e}");
        let e = parse(&["--speed", "fast"]).unwrap_err();
        assert!(e.contains("--speed") && e.contains("`fast`"), "{e}");
    }

    #[cfg(any(feature = "serve", feature = "mavlink"))]
    #[test]
    fn the_pacing_is_the_worlds_and_out_of_range_names_the_flag() {
        use quatcopter_world::Pacing;
        assert_eq!(parse(&[]).unwrap().pacing().unwrap(), Pacing::REAL_TIME);
        assert_eq!(
            parse(&["--speed", "4"]).unwrap().pacing().unwrap(),
            Pacing::RealTime { speed: 4.0 }
        );
        assert_eq!(
            parse(&["--fastest"]).unwrap().pacing().unwrap(),
            Pacing::Fastest
        );
        assert_eq!(
            parse(&["--speed", "lockstep"]).unwrap().pacing().unwrap(),
            Pacing::Lockstep
        );
        let e = parse(&["--speed", "20"])
            .unwrap()
            .pacing()
            .unwrap_err()
            .to_string();
        assert!(e.contains("--speed") && e.contains("[0.1, 10]"), "{e}");
    }
}
