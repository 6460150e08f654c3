//! The shared airspace's format: `[[vehicles]]` merged into the file's
//! defaults, `[[obstacles]]`, `[contact]`, `[downwash]`, `[ranger]`; bad
//! input named at its own place.

use quatcopter_scenario::airspace::{ContactResponse, PilotName, Solid, default_radius};
use quatcopter_scenario::{EXAMPLE, parse};

/// Two hovering vehicles, `a` at the defaults' point and `b` 2 m east of
/// it flown from outside, a box between them.
fn pair() -> String {
    format!(
        "{EXAMPLE}
[[obstacles]]
name = \"crate\"
shape = \"box\"
size = [0.5, 0.5, 1.0]
position = [1.0, 3.0, 0.5]

[[vehicles]]
name = \"a\"

[[vehicles]]
name = \"b\"
pilot = \"outside\"
trajectory = {{ kind = \"hover\", position = [2.0, 0.0, 2.0] }}
vehicle = {{ mass = 0.5 }}
"
    )
}

#[test]
fn a_fleet_file_gives_each_vehicle_its_scenario_merged_into_the_defaults() {
    let s = parse(&pair(), "pair.toml").unwrap();
    let fleet = s.fleet();
    assert_eq!(fleet.len(), 2);
    assert_eq!(
        (fleet[0].name.as_str(), fleet[0].pilot),
        ("a", PilotName::Autopilot)
    );
    assert_eq!(
        (fleet[1].name.as_str(), fleet[1].pilot),
        ("b", PilotName::Outside)
    );
    let (a, b) = (&fleet[0].scenario, &fleet[1].scenario);
    assert_eq!(a.initial().position_i.x, 0.0);
    assert_eq!(b.initial().position_i.x, 2.0);
    // The entry changed the mass and kept the other [vehicle] keys.
    assert_eq!(b.resolved().vehicle.mass, 0.5);
    assert_eq!(b.resolved().vehicle.inertia, a.resolved().vehicle.inertia);
    // The head is the first vehicle, and every vehicle sees the obstacle.
    assert_eq!(s.initial(), a.initial());
    for v in fleet {
        let o = &v.scenario.airspace().obstacles;
        assert_eq!(o.len(), 1);
        assert_eq!(
            o[0].solid,
            Solid::Box {
                size: [0.5, 0.5, 1.0]
            }
        );
        assert_eq!(
            v.scenario.airspace().contact.response,
            ContactResponse::Stop
        );
        assert_eq!(
            v.scenario.airspace().contact.radius,
            default_radius(0.17, 0.17)
        );
    }
}

#[test]
fn a_one_vehicle_file_is_no_fleet_and_keeps_its_meaning() {
    let s = parse(EXAMPLE, "hover.toml").unwrap();
    assert!(s.fleet().is_empty());
    assert!(s.airspace().obstacles.is_empty());
    assert!(s.airspace().downwash.is_none());
    // Nothing new is printed for it.
    assert!(!s.to_toml().contains("contact"), "{}", s.to_toml());
}

#[test]
fn two_vehicles_with_one_name_are_refused_at_the_second_name() {
    let text = pair().replace("name = \"b\"", "name = \"a\"");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicles[1].name"), "{e}");
    assert!(e.message.contains("already the name of vehicles[0]"), "{e}");
    let line = text.lines().position(|l| l == "name = \"a\"").unwrap() + 1;
    let second = text
        .lines()
        .skip(line)
        .position(|l| l == "name = \"a\"")
        .unwrap()
        + line
        + 1;
    assert_eq!(e.line, Some(second), "{e}");
}

#[test]
fn overlapping_start_positions_are_refused_at_the_entry() {
    let text = pair().replace("position = [2.0, 0.0, 2.0]", "position = [0.3, 0.0, 2.0]");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicles[1]"), "{e}");
    assert!(e.message.contains("starts 0.300 m from `a`"), "{e}");
    // Given in the entry's own [initial], the error points there.
    let text = format!("{text}initial = {{ position = [0.2, 0.0, 2.0] }}\n");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(
        e.key.as_deref(),
        Some("vehicles[1].initial.position"),
        "{e}"
    );
    assert_eq!(e.line, Some(text.lines().count()), "{e}");
}

#[test]
fn an_obstacle_with_a_non_positive_size_is_refused_at_its_key() {
    let text = pair().replace("size = [0.5, 0.5, 1.0]", "size = [0.5, 0.0, 1.0]");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("obstacles[0].size[1]"), "{e}");
    assert!(e.message.contains("> 0"), "{e}");
    let line = text.lines().position(|l| l.starts_with("size =")).unwrap() + 1;
    assert_eq!(e.line, Some(line), "{e}");
    let sphere = "[[obstacles]]\nshape = \"sphere\"\nradius = -1.0\nposition = [5.0, 5.0, 5.0]\n";
    let e = parse(&format!("{EXAMPLE}\n{sphere}"), "s.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("obstacles[0].radius"), "{e}");
    let cylinder =
        "[[obstacles]]\nshape = \"cylinder\"\nradius = 1.0\nposition = [5.0, 5.0, 5.0]\n";
    let e = parse(&format!("{EXAMPLE}\n{cylinder}"), "c.toml").unwrap_err();
    assert!(e.message.contains("needs `height`"), "{e}");
}

#[test]
fn an_error_in_an_entry_points_at_the_entry_and_names_the_vehicle() {
    let text = pair().replace("vehicle = { mass = 0.5 }", "vehicle = { mass = -0.5 }");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicles[1].vehicle.mass"), "{e}");
    assert!(e.message.starts_with("vehicle `b`: "), "{e}");
    let line = text
        .lines()
        .position(|l| l.starts_with("vehicle = {"))
        .unwrap()
        + 1;
    assert_eq!(e.line, Some(line), "{e}");
    // A typo in an entry's table is named with the valid keys.
    let text = pair().replace("vehicle = { mass = 0.5 }", "vehicle = { masss = 0.5 }");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicles[1].vehicle.masss"), "{e}");
    // An unknown key of the entry itself.
    let text = pair().replace("pilot = \"outside\"", "pilots = \"outside\"");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicles[1].pilots"), "{e}");
}

#[test]
fn a_vehicle_starting_inside_an_obstacle_is_refused() {
    let text = pair().replace("position = [1.0, 3.0, 0.5]", "position = [2.0, 0.0, 2.0]");
    let e = parse(&text, "pair.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("obstacles[0]"), "{e}");
    assert!(e.message.contains("vehicle `b`"), "{e}");
}

#[test]
fn downwash_and_ranger_resolve_their_defaults() {
    let text = format!("{EXAMPLE}\n[downwash]\n[ranger]\ndirections = [\"down\", \"front\"]\n");
    let s = parse(&text, "d.toml").unwrap();
    let d = s.airspace().downwash.unwrap();
    assert_eq!(d.coefficients, [2267.18, 0.16, -0.11]);
    let r = s.airspace().ranger.as_ref().unwrap();
    assert_eq!((r.max_range, r.rate, r.directions.len()), (4.0, 100.0, 2));
    let bad = text.replace("[ranger]\n", "[ranger]\nrate = 300.0\n");
    let e = parse(&bad, "d.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("ranger.rate"), "{e}");
}
