//! The scenario parser on any bytes: `quatcopter_scenario::parse` returns a
//! scenario or an error, never panics; a scenario that validates takes a few
//! steps without panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = quatcopter_scenario::parse(text, "fuzz.toml") {
        let mut run = s.simulation().start(s.initial());
        for _ in 0..20 {
            if run.step(&mut ()).is_some() {
                break;
            }
        }
    }
});
