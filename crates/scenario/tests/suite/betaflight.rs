//! `[betaflight]`: the stick script resolved entry by entry, and each
//! mistake reported at its key and line.

use quatcopter_scenario::betaflight::StickStep;
use quatcopter_scenario::{EXAMPLE, parse};

fn with(section: &str) -> String {
    format!("{EXAMPLE}\n{section}")
}

#[test]
fn the_script_carries_each_stick_over_until_an_entry_changes_it() {
    let s = parse(
        &with(
            "[betaflight]\n\
             cli = [\"set p_roll = 90\"]\n\
             [[betaflight.sticks]]\nat = 1.0\narm = true\nangle = true\n\
             [[betaflight.sticks]]\nat = 2.0\nthrottle = 0.7\nroll = -0.25\n\
             [[betaflight.sticks]]\nat = 3.0\nlost = true\n",
        ),
        "bf.toml",
    )
    .unwrap();
    let b = s.betaflight().unwrap();
    assert_eq!((b.arm_aux, b.angle_aux, b.blackbox), (1, 2, false));
    assert_eq!(b.cli, ["set p_roll = 90"]);
    assert_eq!(b.sticks_at(0.99), StickStep::REST);
    let at3 = b.sticks_at(3.5);
    assert!(at3.arm && at3.angle && at3.lost);
    assert_eq!((at3.throttle, at3.roll, at3.pitch), (0.7, -0.25, 0.0));
    // Without the section: none.
    assert!(parse(EXAMPLE, "x.toml").unwrap().betaflight().is_none());
}

#[test]
fn each_mistake_names_its_key() {
    for (section, key, says) in [
        (
            "[betaflight]\narm_aux = 0\n",
            "betaflight.arm_aux",
            "from 1 to 12",
        ),
        (
            "[betaflight]\nangle_aux = 1\n",
            "betaflight.angle_aux",
            "other than arm_aux",
        ),
        (
            "[betaflight]\ncli = [\"set x = 1\", \"save\"]\n",
            "betaflight.cli[1]",
            "reboots",
        ),
        (
            "[betaflight]\ncli = [\"  \"]\n",
            "betaflight.cli[0]",
            "non-empty",
        ),
        (
            "[[betaflight.sticks]]\nat = 2.0\n[[betaflight.sticks]]\nat = 1.0\n",
            "betaflight.sticks[1].at",
            "later than",
        ),
        (
            "[[betaflight.sticks]]\nat = 0.0\nthrottle = 1.5\n",
            "betaflight.sticks[0].throttle",
            "[0, 1]",
        ),
        (
            "[[betaflight.sticks]]\nat = 0.0\nroll = -2.0\n",
            "betaflight.sticks[0].roll",
            "[-1, 1]",
        ),
        (
            "[betaflight]\nangle_aux = 0\n[[betaflight.sticks]]\nat = 0.0\nangle = true\n",
            "betaflight.sticks[0].angle",
            "no ANGLE switch",
        ),
        (
            "[betaflight]\nsticks = [{ at = 1.0, rol = 0.5 }]\n",
            "betaflight.sticks[0].rol",
            "roll",
        ),
    ] {
        let e = parse(&with(section), "bf.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some(key), "{e}");
        assert!(e.to_string().contains(says), "{e}");
        assert!(e.line.is_some(), "no line: {e}");
    }
}
