//! A scheme's tunable numbers, read and changed while it flies (a live
//! front end's gain sliders, a ground station's parameters).
//!
//! Each is named `block.key` as the scenario file writes the block
//! (`position.kp.x` is the x component of a `position_control` block
//! `position`'s `kp`). The blocks with tunable numbers: `position_control`
//! and `attitude_control` (`kp.x|y|z`, `kv.x|y|z`, each > 0), `actuator`
//! (`motor_gain` > 0), `gain` (`k`, finite), `pid` (`kp`, `ki`, `kd`,
//! finite). Setting a number changes the law from the next control step;
//! nothing else of the scheme (its wiring, its dynamic blocks' state)
//! changes.

use super::Scheme;
use super::block::Block;
use crate::vehicle::ParamError;

const AXES: [&str; 3] = ["x", "y", "z"];

/// One tunable number of a scheme.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeParameter {
    /// `block.key` (`position.kp.x`, `actuator.motor_gain`, `p.k`).
    pub name: String,
    /// Its value now.
    pub value: f64,
    /// Whether it must be > 0 (gains of the paper's laws), else finite.
    pub positive: bool,
}

/// The key names and values of one block's tunable numbers.
fn block_values(block: &Block) -> Vec<(String, f64, bool)> {
    let gains = |g: &crate::control::Gains| {
        let mut out = Vec::with_capacity(6);
        for (key, v) in [("kp", &g.kp), ("kv", &g.kv)] {
            for (axis, value) in AXES.iter().zip(v.iter()) {
                out.push((format!("{key}.{axis}"), *value, true));
            }
        }
        out
    };
    match block {
        Block::PositionControl(b) => gains(&b.gains),
        Block::AttitudeControl(b) => gains(&b.gains),
        Block::Actuator(b) => vec![("motor_gain".to_owned(), b.gain, true)],
        Block::Gain(k) => vec![("k".to_owned(), *k, false)],
        Block::Pid(p) => vec![
            ("kp".to_owned(), p.kp, false),
            ("ki".to_owned(), p.ki, false),
            ("kd".to_owned(), p.kd, false),
        ],
        _ => Vec::new(),
    }
}

/// The number `key` of `block`, to write.
fn slot<'a>(block: &'a mut Block, key: &str) -> Option<&'a mut f64> {
    let gain = |g: &'a mut crate::control::Gains| -> Option<&'a mut f64> {
        let (which, axis) = key.split_once('.')?;
        let i = AXES.iter().position(|a| *a == axis)?;
        match which {
            "kp" => Some(&mut g.kp[i]),
            "kv" => Some(&mut g.kv[i]),
            _ => None,
        }
    };
    match block {
        Block::PositionControl(b) => gain(&mut b.gains),
        Block::AttitudeControl(b) => gain(&mut b.gains),
        Block::Actuator(b) if key == "motor_gain" => Some(&mut b.gain),
        Block::Gain(k) if key == "k" => Some(k),
        Block::Pid(p) => match key {
            "kp" => Some(&mut p.kp),
            "ki" => Some(&mut p.ki),
            "kd" => Some(&mut p.kd),
            _ => None,
        },
        _ => None,
    }
}

impl Scheme {
    /// Every tunable number, block by block in evaluation order.
    ///
    /// ```
    /// use quatcopter_core::control::CascadeConfig;
    /// use quatcopter_core::scheme::{Scheme, preset};
    /// use quatcopter_core::environment::Environment;
    /// use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};
    /// # use nalgebra::Vector3;
    /// let rotors = RotorGeometry::new(0.17, 0.17, 5e-6, 1e-7).unwrap();
    /// let motor = Motor::from_time_constant(1000.0, 0.05).unwrap();
    /// let vehicle = Vehicle::new(1.0, Vector3::new(0.025, 0.025, 0.03), rotors, motor).unwrap();
    /// let env = Environment::new(9.81).unwrap();
    /// let spec = preset::cascade_spec(&CascadeConfig::paper(), &vehicle, &env, preset::References::Paths);
    /// let mut scheme = Scheme::build(&spec).unwrap();
    /// let kp = |s: &Scheme| s.parameters().into_iter().find(|p| p.name == "position.kp.x").unwrap().value;
    /// assert_eq!(kp(&scheme), 0.2);
    /// scheme.set_parameter("position.kp.x", 0.5).unwrap();
    /// assert_eq!(kp(&scheme), 0.5);
    /// assert!(scheme.set_parameter("position.kp.x", -1.0).is_err());
    /// assert!(scheme.set_parameter("position.kq.x", 1.0).is_err());
    /// ```
    #[must_use]
    pub fn parameters(&self) -> Vec<SchemeParameter> {
        self.order
            .iter()
            .flat_map(|&n| {
                let node = &self.nodes[n];
                block_values(&node.block)
                    .into_iter()
                    .map(|(key, value, positive)| SchemeParameter {
                        name: format!("{}.{key}", node.name),
                        value,
                        positive,
                    })
            })
            .collect()
    }

    /// Sets the number `name` (`block.key`, as [`Scheme::parameters`] names
    /// it) from the next control step.
    ///
    /// # Errors
    /// `parameter` when no block has that number (the message lists the
    /// scheme's), or when `value` is not finite (or not > 0 for a gain of
    /// the paper's laws); the scheme is then unchanged.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let known = || {
            self.parameters()
                .into_iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", ")
        };
        let Some((block, key)) = name.split_once('.') else {
            return Err(ParamError::new(
                "parameter",
                format!("`{name}` is not `block.key`; the scheme's: {}", known()),
            ));
        };
        let Some(node) = self.nodes.iter().position(|n| n.name == block) else {
            return Err(ParamError::new(
                "parameter",
                format!("no block `{block}`; the scheme's numbers: {}", known()),
            ));
        };
        let positive = block_values(&self.nodes[node].block)
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, _, p)| *p);
        let Some(positive) = positive else {
            return Err(ParamError::new(
                "parameter",
                format!(
                    "block `{block}` has no tunable `{key}`; the scheme's numbers: {}",
                    known()
                ),
            ));
        };
        if !value.is_finite() || (positive && value <= 0.0) {
            let rule = if positive { "finite and > 0" } else { "finite" };
            return Err(ParamError::new(
                "parameter",
                format!("`{name}` must be {rule}, got {value}"),
            ));
        }
        if let Some(v) = slot(&mut self.nodes[node].block, key) {
            *v = value;
        }
        Ok(())
    }
}
