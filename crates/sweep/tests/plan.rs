//! A sweep plan: its draws, its runs' scenarios, and its flight over any
//! range of runs giving the rows of the whole sweep.

use quatcopter_scenario::{EXAMPLE, Scenario, parse};
use quatcopter_sweep::{Backend, CHUNK, MAX_RUNS, Plan, SWEEP_STREAM, SweepError, Vary, csv};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The example hover, shortened to `steps` steps of 1 ms, with a seed.
fn base(steps: u32) -> Scenario {
    let text = EXAMPLE.replace(
        "duration = 1.0",
        &format!("duration = {}\nseed = 11", f64::from(steps) * 1e-3),
    );
    parse(&text, "hover.toml").unwrap()
}

fn specs(specs: &[&str]) -> Vec<Vary> {
    specs.iter().map(|s| Vary::parse(s).unwrap()).collect()
}

#[test]
fn the_draws_are_the_stream_in_run_order_whatever_the_range() {
    let vary = specs(&[
        "vehicle.mass=0.9..1.1",
        "sim.divergence_distance=5..5",
        "vehicle.inertia*=0.8..1.2",
    ]);
    let plan = Plan::new(base(10), vary.clone(), 200, MAX_RUNS).unwrap();
    // The stream as the sweep has always drawn it: ChaCha8 seeded with
    // sim.seed, stream SWEEP_STREAM, one f64 per drawing spec, run by run.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    rng.set_stream(SWEEP_STREAM);
    let expected: Vec<Vec<f64>> = (0..200)
        .map(|_| {
            vary.iter()
                .map(|v| {
                    if v.low == v.high {
                        v.low
                    } else {
                        rng.random_range(v.low..=v.high)
                    }
                })
                .collect()
        })
        .collect();
    for range in [0..200, 0..1, 37..38, 63..129, 199..200] {
        for d in plan.draws(range.clone()) {
            assert_eq!(d.values, expected[d.run as usize], "run {}", d.run);
            assert_eq!(d.seed, 11 + d.run);
        }
        assert_eq!(
            plan.draws(range.clone()).count() as u64,
            range.end - range.start
        );
    }
}

#[test]
fn any_split_of_the_runs_flies_the_rows_of_the_whole_sweep() {
    // More runs than a chunk, so the flight crosses a chunk boundary.
    let runs = CHUNK + 6;
    let vary = specs(&[
        "vehicle.mass=0.8..1.2",
        "controller.position_gains.kp*=0.5..2",
    ]);
    let plan = Plan::new(base(20), vary, runs, MAX_RUNS).unwrap();
    for backend in [Backend::Batch, Backend::Simulation] {
        let whole = plan.fly(0..runs, backend, &|_| {}).unwrap();
        assert_eq!(whole.len() as u64, runs);
        let mut parts = Vec::new();
        for range in [0..7, 7..CHUNK + 1, CHUNK + 1..runs] {
            parts.extend(plan.fly(range, backend, &|_| {}).unwrap());
        }
        assert_eq!(parts, whole, "{backend:?}");
        assert_eq!(csv(&plan, &parts), csv(&plan, &whole));
        assert!(whole.iter().enumerate().all(|(i, r)| r.run == i as u64));
    }
}

#[test]
fn a_varied_key_is_set_typed_and_its_derived_defaults_follow() {
    let plan = Plan::new(base(10), specs(&["vehicle.mass=0.5..2"]), 5, MAX_RUNS).unwrap();
    for d in plan.draws(0..5) {
        let s = plan.scenario(&d).unwrap();
        let m = d.values[0];
        assert_eq!(s.simulation().vehicle().mass(), m);
        assert_eq!(s.seed(), d.seed);
        // No [initial] in the file: the rotors start at this mass's hover.
        let hover = (m * 9.81 / (4.0 * 5.0e-6_f64)).sqrt();
        assert_eq!(s.initial().rotor_speeds.x, hover);
    }
    // A factor scales the resolved value, defaults included.
    let plan = Plan::new(
        base(10),
        specs(&["controller.attitude_gains.kv*=2..2"]),
        1,
        MAX_RUNS,
    )
    .unwrap();
    let s = plan.scenario(&plan.draw(0)).unwrap();
    assert_eq!(
        s.get("controller.attitude_gains.kv").unwrap().as_float(),
        Some(40.0)
    );
}

#[test]
fn bad_plans_name_the_spec_and_what_would_be_valid() {
    let e = Plan::new(base(10), specs(&["vehicle.mas=1..2"]), 2, MAX_RUNS).unwrap_err();
    let said = e.to_string();
    assert!(matches!(e, SweepError::Key { .. }), "{said}");
    assert!(
        said.starts_with("vary `vehicle.mas=1..2`: `vehicle.mas`: "),
        "{said}"
    );
    assert!(said.contains("did you mean `vehicle.mass`?"), "{said}");
    assert!(
        !said.contains("resolved") && !said.contains(":84"),
        "{said}"
    );

    let e = Plan::new(
        base(10),
        specs(&["controller.attitude_error*=1..2"]),
        2,
        MAX_RUNS,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("`controller.attitude_error`: the value is \"geodesic\", not a number"),
        "{e}"
    );

    let e = Plan::new(base(10), Vec::new(), 0, MAX_RUNS)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "runs = 0: a sweep flies at least 1 run");
    for runs in [u64::MAX, 100_000_000_000, MAX_RUNS + 1] {
        let e = Plan::new(base(10), Vec::new(), runs, MAX_RUNS)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            format!("runs = {runs} is above the limit max_runs = 1000000")
        );
    }
    assert!(Plan::new(base(10), Vec::new(), 3, 3).is_ok());

    // A drawn value that is not physical names the run, the value, the key
    // and the spec, and no line of the file (which holds the old value).
    let plan = Plan::new(
        base(10),
        specs(&["vehicle.mass=0.9..1.1", "sim.dt=0.1..0.1"]),
        3,
        MAX_RUNS,
    );
    let e = plan.unwrap_err().to_string();
    assert!(e.starts_with("run 0 (seed 11, vehicle.mass = "), "{e}");
    assert!(e.contains("sim.dt = 0.1)"), "{e}");
    assert!(e.contains("hover.toml: `sim.dt`: drawn by vary `sim.dt=0.1..0.1`: 0.1 s is larger than sim.duration"), "{e}");
}

#[test]
fn the_backend_is_the_batch_where_every_run_can_fly_in_it() {
    let plan = Plan::new(base(10), specs(&["vehicle.mass=0.9..1.1"]), 3, MAX_RUNS).unwrap();
    assert_eq!(
        plan.backend(Backend::Auto, &|_| {}).unwrap(),
        Backend::Batch
    );
    assert_eq!(
        plan.backend(Backend::Simulation, &|_| {}).unwrap(),
        Backend::Simulation
    );
    // A control rate below the step rate, sensors and the world fly in it.
    let plan = Plan::new(base(10), specs(&["controller.rate=500..500"]), 3, MAX_RUNS).unwrap();
    assert_eq!(
        plan.backend(Backend::Auto, &|_| {}).unwrap(),
        Backend::Batch
    );
    let noisy = parse(
        include_str!("../../../scenarios/paper-circle-turbulence-noisy.toml"),
        "paper-circle-turbulence-noisy.toml",
    )
    .unwrap();
    let plan = Plan::new(noisy, specs(&["vehicle.mass=0.9..1.1"]), 3, MAX_RUNS).unwrap();
    assert_eq!(
        plan.backend(Backend::Auto, &|_| {}).unwrap(),
        Backend::Batch
    );
    // A block-diagram scheme is not the batch's.
    let scheme = parse(
        include_str!("../../../scenarios/paper-circle-scheme.toml"),
        "paper-circle-scheme.toml",
    )
    .unwrap();
    let plan = Plan::new(scheme, specs(&["vehicle.mass=0.9..1.1"]), 3, MAX_RUNS).unwrap();
    assert_eq!(
        plan.backend(Backend::Auto, &|_| {}).unwrap(),
        Backend::Simulation
    );
    let e = plan
        .backend(Backend::Batch, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("the batch backend cannot fly the sweep: run 0: a block-diagram scheme (schemes fly one vehicle at a time: Simulation::run) is not supported by the batch engine"),
        "{e}"
    );
}

#[test]
fn a_sweep_varies_the_figures_of_a_preset_vehicle() {
    // The file names a preset and gives none of its figures: --vary sets and
    // scales them as it would a vehicle of its own (the plan reads the
    // resolved scenario).
    let text = EXAMPLE.replace(
        "[vehicle]\nmass = 1.0\ninertia = [0.025, 0.025, 0.030]\narm = [0.17, 0.17]\nthrust_coefficient = 5.0e-6\ndrag_coefficient = 1.0e-7\n\n[vehicle.motor]\nidle_speed = 1000.0\ntime_constant = 0.05\n",
        "[vehicle]\npreset = \"crazyflie-2.1\"\n",
    );
    let base = parse(
        &text.replace("duration = 1.0", "duration = 0.01"),
        "cf.toml",
    )
    .unwrap();
    let vary = specs(&[
        "vehicle.mass=0.028..0.034",
        "vehicle.inertia*=0.9..1.1",
        "vehicle.motor.fall_time_constant*=0.5..2",
    ]);
    let plan = Plan::new(base.clone(), vary, 20, MAX_RUNS).unwrap();
    let cf = base.simulation().vehicle().clone();
    for d in plan.draws(0..20) {
        let s = plan.scenario(&d).unwrap();
        let v = s.simulation().vehicle();
        assert_eq!(v.mass(), d.values[0]);
        assert!((v.inertia().x - cf.inertia().x * d.values[1]).abs() < 1e-18);
        let fall = cf.motor().fall_time_constant() * d.values[2];
        assert!((v.motor().fall_time_constant() - fall).abs() < 1e-15);
        // The rest is the preset's.
        assert_eq!(v.rotors(), cf.rotors());
        assert_eq!(
            v.motor().rise_time_constant(),
            cf.motor().rise_time_constant()
        );
        assert_eq!(
            s.resolved().vehicle.preset.as_deref(),
            Some("crazyflie-2.1")
        );
    }
}
