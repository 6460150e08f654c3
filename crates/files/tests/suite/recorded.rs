//! A flight flown live (the world's recording and its run's outcome)
//! written as a run folder gives the files `quatcopter run` writes for the
//! same flight: log.csv byte for byte, the same summary statistics.

use quatcopter_files::{Flown, FlyOptions, fly, write_flown};
use quatcopter_world::{Command, Reply, World};

const HOVER: &str = include_str!("../../../../scenarios/hover.toml");

#[test]
fn a_worlds_recording_writes_the_folder_run_writes() {
    let scenario = quatcopter_scenario::parse(HOVER, "hover.toml").unwrap();
    let tmp = std::env::temp_dir().join(format!("quatcopter-recorded-{}", std::process::id()));
    let (ran, live) = (tmp.join("run"), tmp.join("live"));
    let run = fly(
        &scenario,
        "hover.toml",
        "hover",
        &ran,
        &FlyOptions::default(),
        &mut |_| {},
    )
    .unwrap();
    // The world flies the scenario as `run` does; its last sample is at
    // the run's last tick, so one more step records it.
    let mut world = World::new("hover", scenario.clone());
    let ticks = scenario.simulation().clock().steps();
    for _ in 0..=ticks {
        assert!(world.tick());
    }
    let Reply::Recording(rec) = world.apply(Command::Recording).unwrap() else {
        panic!("a recording")
    };
    let mut samples = rec.samples.iter().map(|s| s.sample(s.wind_i));
    let outcome = world.run().outcome();
    let flown = Flown {
        scenario: &scenario,
        label: "hover.toml",
        name: "hover",
        outcome: &outcome,
        wall_time: 0.0,
    };
    let wrote = write_flown(&live, &flown, &mut samples, &mut |dir| {
        std::fs::create_dir(dir.join("blackbox"))
            .map_err(quatcopter_files::FilesError::write(dir.join("blackbox")))
    })
    .unwrap();
    let read = |d: &std::path::Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(read(&ran, "log.csv"), read(&live, "log.csv"));
    assert_eq!(read(&ran, "scenario.toml"), read(&live, "scenario.toml"));
    assert!(live.join("replay.html").is_file() && live.join("blackbox").is_dir());
    assert_eq!(wrote.summary.log_rows, run.summary.log_rows);
    let (a, b) = (&wrote.outcome.summary, &run.outcome.summary);
    assert_eq!(a.max_position_error, b.max_position_error);
    assert_eq!(a.max_tilt, b.max_tilt);
    std::fs::remove_dir_all(&tmp).unwrap();
}
