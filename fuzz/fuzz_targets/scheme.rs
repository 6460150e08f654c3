//! The scheme parser: the input is a `[controller.scheme]` section (blocks,
//! wires, output), appended to the paper's circle without its scheme. It
//! builds a scheme or returns an error, never panics; a scheme that builds
//! computes a few steps without panicking.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

/// `scenarios/paper-circle-scheme.toml` up to its scheme, with its
/// trajectory and initial state moved before it.
fn base() -> &'static str {
    static BASE: OnceLock<String> = OnceLock::new();
    BASE.get_or_init(|| {
        let full = include_str!("../../scenarios/paper-circle-scheme.toml");
        let scheme = full.find("[controller.scheme]").expect("a scheme section");
        let trajectory = full.find("[trajectory]").expect("a trajectory section");
        let controller = full.find("[controller]").expect("a controller section");
        format!(
            "{}{}{}",
            &full[..controller],
            &full[trajectory..],
            &full[controller..scheme]
        )
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(section) = std::str::from_utf8(data) else {
        return;
    };
    let text = format!("{}{section}", base());
    if let Ok(s) = quatcopter_scenario::parse(&text, "fuzz-scheme.toml") {
        let mut run = s.simulation().start(s.initial());
        for _ in 0..20 {
            if run.step(&mut ()).is_some() {
                break;
            }
        }
    }
});
