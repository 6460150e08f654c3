//! The controller's parameters and the autopilot's settings, read and set
//! while the world flies, and what a gain changes.

use crate::common::*;
use quatcopter_world::{Command, FlightMode, ParamValue, Reply, World};

fn parameter(s: &mut World, name: &str) -> ParamValue {
    let Reply::Parameters { parameters } = s.apply(Command::Parameters).unwrap() else {
        panic!()
    };
    parameters
        .into_iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .value
}

#[test]
fn cascade_parameters_set_and_read_back() {
    let mut s = session(HOVER);
    assert_eq!(parameter(&mut s, "K_pt.x"), ParamValue::Number(0.2));
    let Reply::Parameters { parameters } = s
        .apply(Command::SetParameter {
            name: "K_pt".into(),
            value: ParamValue::Number(0.8),
        })
        .unwrap()
    else {
        panic!()
    };
    assert_eq!(parameters.len(), 3);
    for axis in ["x", "y", "z"] {
        assert_eq!(
            parameter(&mut s, &format!("K_pt.{axis}")),
            ParamValue::Number(0.8)
        );
    }
    ok(
        &mut s,
        Command::SetParameter {
            name: "attitude_error".into(),
            value: ParamValue::Choice("paper".into()),
        },
    );
    assert_eq!(
        parameter(&mut s, "attitude_error"),
        ParamValue::Choice("paper".into())
    );
    for (name, value, says) in [
        ("K_pt", ParamValue::Number(-1.0), "(0, 100]"),
        ("K_pt", ParamValue::Number(f64::NAN), "NaN"),
        ("K_pq", ParamValue::Number(1.0), "known: K_pt.x"),
        ("K_pt.w", ParamValue::Number(1.0), "x, y or z"),
        (
            "attitude_error",
            ParamValue::Choice("best".into()),
            "geodesic, paper",
        ),
        (
            "acceleration_feedforward",
            ParamValue::Number(1.0),
            "true or false",
        ),
    ] {
        let e = s
            .apply(Command::SetParameter {
                name: name.into(),
                value,
            })
            .unwrap_err();
        assert_eq!(e.field, name);
        assert!(e.to_string().contains(says), "{e}");
    }
    assert_eq!(parameter(&mut s, "K_pt.y"), ParamValue::Number(0.8));
}

#[test]
fn a_higher_position_gain_arrives_sooner() {
    // Eq. (9) is a second-order loop per axis, ω_n = √K_pt, ζ = K_vt /
    // (2 √K_pt): with K_pt = 0.8 and K_vt = 1.5 (ω_n doubled, the same ζ)
    // a step is followed faster than with the paper's 0.2 and 0.75.
    let err_after = |kp: f64, kv: f64| {
        let mut s = session(HOVER);
        fly(&mut s, 20.0);
        for (name, v) in [("K_pt", kp), ("K_vt", kv)] {
            ok(
                &mut s,
                Command::SetParameter {
                    name: name.into(),
                    value: ParamValue::Number(v),
                },
            );
        }
        let target = position(&s) + nalgebra::Vector3::new(1.0, 0.0, 0.0);
        ok(&mut s, Command::Hold);
        let FlightMode::Hold { yaw, .. } = *s.mode() else {
            panic!()
        };
        ok(
            &mut s,
            Command::GoTo {
                position: target.into(),
                yaw: Some(yaw),
                speed: Some(20.0),
            },
        );
        let dt = s.scenario().simulation().clock().dt();
        let mut integral = 0.0;
        for _ in 0..seconds(&s, 10.0) {
            ticks(&mut s, 1);
            integral += (position(&s) - target).norm() * dt;
        }
        integral
    };
    // ∫‖r − r_target‖ dt over 10 s, m·s.
    let (slow, fast) = (err_after(0.2, 0.75), err_after(0.8, 1.5));
    assert!(fast < 0.7 * slow, "{fast} vs {slow}");
}

#[test]
fn scheme_parameters_set_and_read_back() {
    let mut s = session(CIRCLE_SCHEME);
    assert_eq!(parameter(&mut s, "position.kp.x"), ParamValue::Number(0.2));
    ok(
        &mut s,
        Command::SetParameter {
            name: "position.kp.x".into(),
            value: ParamValue::Number(0.4),
        },
    );
    assert_eq!(parameter(&mut s, "position.kp.x"), ParamValue::Number(0.4));
    let e = s
        .apply(Command::SetParameter {
            name: "K_pt".into(),
            value: ParamValue::Number(0.4),
        })
        .unwrap_err();
    assert!(e.message.contains("position.kp.x"), "{e}");
}
