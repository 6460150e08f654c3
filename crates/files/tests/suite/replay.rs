//! The replay collector keeps a bounded number of evenly spaced frames.

use quatcopter_core::sim::Sample;
use quatcopter_files::replay::ReplayCollector;

fn hover(duration: &str) -> quatcopter_scenario::Scenario {
    let text = quatcopter_files::builtin::get("hover")
        .unwrap()
        .replace("duration = 30.0", &format!("duration = {duration}"));
    quatcopter_scenario::parse(&text, "hover").unwrap()
}

/// The `t` of each frame in a rendered page's title and data are not read
/// back here; `frames()` and `every()` say what the page holds.
#[test]
fn a_long_run_is_decimated_to_at_most_the_limit() {
    let s = hover("0.95"); // 96 log rows at 100 Hz
    let mut r = ReplayCollector::with_max_frames("hover", &s, 96, 10);
    let mut seen = 0;
    s.simulation().run(s.initial(), &mut |x: &Sample<'_>| {
        r.push(x);
        seen += 1;
    });
    assert_eq!(seen, 96);
    // 96 samples into 10 frames: every 16th (0, 16, ..., 80) and the last.
    assert_eq!(r.every(), 16);
    assert_eq!(r.frames(), 7);
    let html = r.render().unwrap();
    assert!(html.contains("one frame every 16 log rows: 7 frames"));
}

#[test]
fn a_short_run_keeps_every_frame() {
    let s = hover("0.5");
    let mut r = ReplayCollector::new("hover", &s, 51);
    s.simulation()
        .run(s.initial(), &mut |x: &Sample<'_>| r.push(x));
    assert_eq!((r.every(), r.frames()), (1, 51));
    assert!(!r.render().unwrap().contains("one frame every"));
}

#[test]
fn nothing_is_reserved_for_the_whole_run_up_front() {
    // A run announcing 1e15 log rows: only the kept frames are reserved
    // (reserving the rows aborted the process: "capacity overflow").
    let s = hover("0.1");
    let mut r = ReplayCollector::new("hover", &s, 1_000_000_000_000_000);
    s.simulation()
        .run(s.initial(), &mut |x: &Sample<'_>| r.push(x));
    assert_eq!(r.frames(), 11);
}
