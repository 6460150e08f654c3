use super::*;

/// A small replay: a quarter circle with one flip-like roll.
fn sample(n: usize) -> Replay {
    let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let position = time
        .iter()
        .map(|&t| [3.0 * t.cos(), 3.0 * t.sin(), 2.0 + 0.1 * t])
        .collect();
    let attitude = time
        .iter()
        .map(|&t| {
            let a = 0.5 * t;
            [a.cos(), a.sin(), 0.0, 0.0]
        })
        .collect();
    let rotor_speeds = time
        .iter()
        .map(|&t| [452.0 + t, 451.0, 453.5 - t, 450.25])
        .collect();
    let desired_position = time
        .iter()
        .enumerate()
        .map(|(i, &t)| (i != 3).then(|| [3.0 * t.cos(), 3.0 * t.sin(), 2.0]))
        .collect();
    let ghost_times = time
        .first()
        .into_iter()
        .chain(time.last())
        .copied()
        .collect();
    Replay {
        title: "test <run> & \"more\"".into(),
        time,
        position,
        attitude,
        rotor_speeds,
        desired_position,
        wind: Some(vec![[1.0, -0.5, 0.0]; n]),
        vehicle: VehicleGeometry::default(),
        objects: vec![
            SceneObject::Robot {
                position: [0.0, 0.0, 0.0],
                height: 0.8,
            },
            SceneObject::Marker {
                position: [1.0, 1.0, 1.0],
                label: "</script><b>x</b>".into(),
            },
        ],
        ghost_times,
    }
}

/// Extracts the embedded JSON payload from a rendered page.
fn payload_of(html: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"replay-data\">";
    let start = html.find(open).expect("data script") + open.len();
    let len = html[start..].find("</script>").expect("end of data");
    serde_json::from_str(&html[start..start + len]).expect("valid JSON")
}

#[test]
fn html_is_self_contained() {
    let html = render_html(&sample(50)).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    for forbidden in [
        "http://",
        "https://",
        "<script src",
        "<link",
        "@import",
        "url(",
    ] {
        assert!(
            !html.to_ascii_lowercase().contains(forbidden),
            "found {forbidden:?}"
        );
    }
    // Exactly two script elements: the data and the inline renderer.
    assert_eq!(html.matches("<script").count(), 2);
    assert_eq!(html.matches("</script>").count(), 2);
    assert!(html.contains("id=\"time\""));
    assert!(html.contains("type=\"range\""));
    assert!(html.contains("window.quatcopterReplay"));
    assert!(!html.contains("@@QUATCOPTER_"));
}

#[test]
fn embedded_sources_are_safe_to_inline() {
    assert!(!REPLAY_JS.to_ascii_lowercase().contains("</script"));
    assert!(!REPLAY_CSS.to_ascii_lowercase().contains("</style"));
    for ph in [PH_TITLE, PH_CSS, PH_JS, PH_DATA] {
        assert_eq!(TEMPLATE_HTML.matches(ph).count(), 1, "{ph}");
        assert!(!REPLAY_JS.contains(ph) && !REPLAY_CSS.contains(ph));
    }
}

#[test]
fn title_and_labels_are_escaped() {
    let html = render_html(&sample(10)).unwrap();
    assert!(html.contains("<title>test &lt;run&gt; &amp; &quot;more&quot;</title>"));
    // The marker label cannot close the data script.
    assert!(!html.contains("</script><b>"));
    let payload = payload_of(&html);
    assert_eq!(payload["objects"][1]["label"], "</script><b>x</b>");
    assert_eq!(payload["title"], "test <run> & \"more\"");
}

#[test]
fn output_is_deterministic() {
    let a = render_html(&sample(300)).unwrap();
    let b = render_html(&sample(300)).unwrap();
    assert_eq!(a, b);
    let mut other = sample(300);
    other.position[7][2] += 0.5;
    assert_ne!(a, render_html(&other).unwrap());
}

#[test]
fn data_round_trips_within_quantisation() {
    let replay = sample(257);
    let payload = payload_of(&render_html(&replay).unwrap());
    assert_eq!(payload["format"], DATA_FORMAT);
    assert_eq!(payload["frameCount"], 257);
    let column = |name: &str| payload["columns"][name].as_str().unwrap().to_string();

    // Time: float64, exact.
    assert_eq!(encode::decode_f64(&column("t")).unwrap(), replay.time);

    // Everything else: float32, relative error <= 2^-24.
    let check = |name: &str, original: Vec<f64>| {
        let decoded = encode::decode_f32(&column(name)).unwrap();
        assert_eq!(decoded.len(), original.len(), "{name}");
        for (a, b) in original.iter().zip(&decoded) {
            assert!(
                (a - b).abs() <= a.abs() * 2f64.powi(-24),
                "{name}: {a} vs {b}"
            );
        }
    };
    let flat3 = |rows: &[[f64; 3]]| rows.iter().flatten().copied().collect::<Vec<_>>();
    let flat4 = |rows: &[[f64; 4]]| rows.iter().flatten().copied().collect::<Vec<_>>();
    check("position", flat3(&replay.position));
    check("attitude", flat4(&replay.attitude));
    check("rotorSpeeds", flat4(&replay.rotor_speeds));
    // A sample with no desired position is NaN in the page's column.
    let desired: Vec<[f64; 3]> = replay
        .desired_position
        .iter()
        .map(|d| d.unwrap_or([f64::NAN; 3]))
        .collect();
    assert!(replay.desired_position[3].is_none());
    let decoded = encode::decode_f32(&column("desiredPosition")).unwrap();
    assert!(decoded[9..12].iter().all(|v| v.is_nan()));
    for (i, (a, b)) in flat3(&desired).iter().zip(&decoded).enumerate() {
        if !(9..12).contains(&i) {
            assert!((a - b).abs() <= a.abs() * 2f64.powi(-24), "desired {i}");
        }
    }
    check("wind", flat3(replay.wind.as_ref().unwrap()));

    assert_eq!(payload["vehicle"]["arm"][0], 0.15);
    assert_eq!(payload["objects"][0]["kind"], "robot");
    assert_eq!(payload["ghostTimes"][1], replay.time[256]);
}

#[test]
fn no_wind_is_null() {
    let mut replay = sample(5);
    replay.wind = None;
    let payload = payload_of(&render_html(&replay).unwrap());
    assert!(payload["columns"]["wind"].is_null());
}

#[test]
fn mismatched_lengths_are_rejected() {
    let mut replay = sample(20);
    replay.attitude.pop();
    assert_eq!(
        render_html(&replay).unwrap_err(),
        ReplayError::LengthMismatch {
            column: "attitude",
            expected: 20,
            found: 19
        }
    );
    let mut replay = sample(20);
    replay.wind = Some(vec![[0.0; 3]; 3]);
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::LengthMismatch { column: "wind", .. })
    ));
}

#[test]
fn nan_is_rejected_naming_column_and_row() {
    let mut replay = sample(20);
    replay.position[13][1] = f64::NAN;
    let err = render_html(&replay).unwrap_err();
    assert!(matches!(
        &err,
        ReplayError::NonFinite { column, row: 13, .. } if column == "y"
    ));
    let msg = err.to_string();
    assert!(msg.contains("`y`") && msg.contains("row 13"), "{msg}");

    let mut replay = sample(20);
    replay.rotor_speeds[4][2] = f64::INFINITY;
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::NonFinite { ref column, row: 4, .. }) if column == "omega3"
    ));

    let mut replay = sample(20);
    replay.time[0] = f64::NAN;
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::NonFinite { ref column, row: 0, .. }) if column == "t"
    ));

    let mut replay = sample(20);
    replay.wind.as_mut().unwrap()[19][0] = f64::NEG_INFINITY;
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::NonFinite { ref column, row: 19, .. }) if column == "wind_x"
    ));

    let mut replay = sample(20);
    replay.desired_position[2] = Some([0.0, 0.0, 1e39]);
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::OutOfRange { ref column, row: 2, .. }) if column == "z_d"
    ));
}

#[test]
fn other_invalid_inputs_are_rejected() {
    let mut replay = sample(0);
    replay.ghost_times.clear();
    assert_eq!(replay.validate(), Err(ReplayError::Empty));

    let mut replay = sample(10);
    replay.time[5] = replay.time[4];
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::TimeNotIncreasing { row: 5, .. })
    ));

    let mut replay = sample(10);
    replay.attitude[3] = [0.0; 4];
    assert_eq!(
        replay.validate(),
        Err(ReplayError::ZeroQuaternion { row: 3 })
    );

    let mut replay = sample(10);
    replay.vehicle.rotor_radius = 0.0;
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::InvalidGeometry {
            field: "rotor_radius",
            ..
        })
    ));

    let mut replay = sample(10);
    replay.objects[0] = SceneObject::Robot {
        position: [0.0, f64::NAN, 0.0],
        height: 1.0,
    };
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::InvalidObject { index: 0, .. })
    ));

    let mut replay = sample(10);
    replay.ghost_times.push(99.0);
    assert!(matches!(
        replay.validate(),
        Err(ReplayError::GhostTimeOutOfRange { index: 2, .. })
    ));
}

#[test]
fn single_sample_renders() {
    let mut replay = sample(1);
    replay.ghost_times = vec![0.0];
    assert!(render_html(&replay).is_ok());
}

#[test]
fn evenly_spaced_ghosts() {
    let replay = sample(101);
    let ghosts = replay.evenly_spaced_ghost_times(4);
    assert_eq!(ghosts.len(), 4);
    assert_eq!(ghosts[0], 0.0);
    assert!((ghosts[3] - 0.75).abs() < 1e-12);
}

#[test]
fn sixty_seconds_at_100_hz_is_small() {
    let replay = sample(6001);
    let html = render_html(&replay).unwrap();
    assert!(html.len() < 5_000_000, "{} bytes", html.len());
}
