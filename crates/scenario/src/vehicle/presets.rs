//! The vehicles quatcopter ships: one TOML file per preset in the
//! repository's `vehicles/` folder, built into the library. Each file is a
//! `[vehicle]` table (with its `[vehicle.motor]`, and a `[vehicle.battery]`
//! when the vehicle's pack is known) that a scenario names by
//! `[vehicle] preset = "NAME"`; its first comment line describes it and a
//! `# source: ` line says where its figures come from (each figure's source
//! is in `docs/vehicles.md`).

use quatcopter_core::vehicle::Vehicle as CoreVehicle;

use super::RawVehicle;

/// The vehicle a scenario flies when it names none (no `[vehicle]`, or an
/// empty one): PX4 SIH's generic quad-X, the vehicle of the paper's
/// examples.
pub const DEFAULT_PRESET: &str = "px4-sih-quadx";

/// A preset vehicle: its name and its file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Preset {
    /// What `[vehicle] preset` names it by.
    pub name: &'static str,
    /// Its file, `vehicles/NAME.toml`.
    pub text: &'static str,
}

macro_rules! presets {
    ($($name:literal),* $(,)?) => {
        /// Every preset, in the order `quatcopter vehicles` lists them.
        pub const PRESETS: &[Preset] = &[
            $(Preset { name: $name, text: include_str!(concat!("../../../../vehicles/", $name, ".toml")) }),*
        ];
    };
}

presets!(
    "px4-sih-quadx",
    "crazyflie-2.1",
    "crazyflie-brushless",
    "x500",
    "hummingbird",
    "fpv-5in",
);

/// The preset `name`.
///
/// ```
/// use quatcopter_scenario::vehicle::{preset, DEFAULT_PRESET};
/// assert_eq!(preset(DEFAULT_PRESET).unwrap().name, "px4-sih-quadx");
/// assert!(preset("crazyflie-2.1").unwrap().description().contains("Crazyflie"));
/// assert!(preset("no-such").is_none());
/// ```
#[must_use]
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

/// The presets' names, quoted and joined, for messages.
#[must_use]
pub fn names() -> String {
    crate::trace::quoted(&PRESETS.iter().map(|p| p.name).collect::<Vec<_>>())
}

impl Preset {
    /// Its one-line description: the file's first comment line.
    #[must_use]
    pub fn description(&self) -> &'static str {
        self.comment_lines().next().unwrap_or("")
    }

    /// Where its figures come from: the file's `# source: ` line.
    #[must_use]
    pub fn source(&self) -> &'static str {
        self.comment_lines()
            .find_map(|l| l.strip_prefix("source: "))
            .unwrap_or("")
    }

    fn comment_lines(&self) -> impl Iterator<Item = &'static str> {
        self.text
            .lines()
            .take_while(|l| l.starts_with('#'))
            .filter_map(|l| l.strip_prefix("# "))
    }

    /// Its `[vehicle]` table as a scenario's raw section.
    ///
    /// # Errors
    /// The file's error, should a built-in file not parse (the tests read
    /// every one).
    pub fn raw(&self) -> Result<RawVehicle, String> {
        let table: toml::Table = toml::from_str(self.text).map_err(|e| e.to_string())?;
        let vehicle = table
            .get("vehicle")
            .cloned()
            .ok_or_else(|| "no [vehicle] table".to_owned())?;
        vehicle
            .try_into()
            .map_err(|e: toml::de::Error| e.to_string())
    }

    /// The vehicle it builds (with its battery, if the file has one), under
    /// `gravity` (m/s²).
    ///
    /// ```
    /// let x500 = quatcopter_scenario::vehicle::preset("x500").unwrap();
    /// let v = x500.vehicle(9.81).unwrap();
    /// assert_eq!(v.mass(), 2.0);
    /// assert!((v.thrust_to_weight(9.81) - 1.743).abs() < 1e-3);
    /// ```
    ///
    /// # Errors
    /// The file's error, should a built-in file not validate.
    pub fn vehicle(&self, gravity: f64) -> Result<CoreVehicle, crate::ScenarioError> {
        let raw = self.raw().map_err(|e| {
            crate::ScenarioError::at(None, self.name, None, None, format!("the preset: {e}"))
        })?;
        let limits = crate::Limits::default();
        let cx = crate::context::Ctx {
            text: None,
            file: self.name,
            limits: &limits,
            overridden: &[],
            schema: crate::schema::schema(),
        };
        let (_, core) = super::build(&raw, true, gravity, &cx)?;
        Ok(core)
    }
}
