//! The firmware process: reaped on drop and when the parent is killed, one
//! per machine, a hang or an exit reported by the bridge in bounded time.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use quatcopter_betaflight::bridge::BridgeError;
use quatcopter_betaflight::setup::Setup;
use quatcopter_betaflight::sitl::{Sitl, SitlError, SitlOptions, check_ports};

use crate::rig::{Hands, Rig, exclusive, firmware};

/// Whether process `pid` is gone (or a zombie nobody reaped yet).
fn gone(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(stat) => stat
            .rsplit(')')
            .next()
            .is_some_and(|rest| rest.trim_start().starts_with('Z')),
    }
}

fn wait_gone(pid: u32, within: Duration) -> bool {
    let end = Instant::now() + within;
    while Instant::now() < end {
        if gone(pid) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    gone(pid)
}

#[test]
#[ignore = "needs the Betaflight SITL: crates/betaflight/firmware-tests.sh"]
fn dropped_sitl_is_reaped_and_leaves_no_folder_and_a_second_is_refused() {
    let _one = exclusive();
    let sitl = Sitl::start(&firmware(), SitlOptions::default()).expect("starts");
    let pid = sitl.pid().expect("running");
    let dir = sitl.dir().to_path_buf();
    assert!(dir.starts_with(std::env::temp_dir()));
    assert!(
        dir.join("eeprom.bin").exists(),
        "the firmware writes its settings in its folder"
    );
    let second = Sitl::start(&firmware(), SitlOptions::default()).unwrap_err();
    assert!(matches!(second, SitlError::AlreadyRunning), "{second}");
    let e = check_ports().unwrap_err();
    println!("[process] a second SITL: {second}; the ports: {e}");
    assert!(e.to_string().contains("port 9003"), "{e}");
    drop(sitl);
    assert!(gone(pid), "the firmware outlived its Sitl");
    assert!(!dir.exists(), "the scratch folder was left behind");
}

/// Not a test of its own: the child process of
/// `killed_parent_takes_the_firmware_with_it` (does nothing unless
/// `QUATCOPTER_BF_CHILD` is set).
#[test]
#[ignore = "a helper process of killed_parent_takes_the_firmware_with_it"]
fn child_holding_a_firmware() {
    if std::env::var_os("QUATCOPTER_BF_CHILD").is_none() {
        return;
    }
    let sitl = Sitl::start(&firmware(), SitlOptions::default()).expect("starts");
    println!("FIRMWARE {} {}", sitl.pid().unwrap(), sitl.dir().display());
    std::thread::sleep(Duration::from_secs(60));
}

#[test]
#[ignore = "needs the Betaflight SITL: crates/betaflight/firmware-tests.sh"]
fn killed_parent_takes_the_firmware_with_it() {
    let _one = exclusive();
    for (signal, name) in [
        (libc::SIGTERM, "SIGTERM"),
        (libc::SIGINT, "SIGINT (Ctrl-C)"),
    ] {
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args([
                "--ignored",
                "--exact",
                "process::child_holding_a_firmware",
                "--nocapture",
                "--test-threads=1",
            ])
            .env("QUATCOPTER_BF_CHILD", "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        let (pid, dir) = loop {
            let line = lines
                .next()
                .expect("the child reports its firmware")
                .unwrap();
            // libtest prints `test NAME ... ` before it, on the same line.
            if let Some(rest) = line.split("FIRMWARE ").nth(1) {
                let (pid, dir) = rest.split_once(' ').unwrap();
                break (pid.parse::<u32>().unwrap(), dir.to_string());
            }
        };
        // Another process holds the ports: named.
        let e = check_ports().unwrap_err();
        assert!(e.to_string().contains("already in use"), "{e}");
        // SAFETY: signalling our own child.
        unsafe { libc::kill(child.id() as i32, signal) };
        let status = child.wait().unwrap();
        assert!(
            wait_gone(pid, Duration::from_secs(3)),
            "firmware {pid} orphaned after {name}"
        );
        println!("[process] parent killed by {name} ({status}): its firmware {pid} gone");
        // Its leader thread shows as a zombie while its other threads still
        // exit; the ports are free once the last one has.
        let end = Instant::now() + Duration::from_secs(3);
        while check_ports().is_err() && Instant::now() < end {
            std::thread::sleep(Duration::from_millis(20));
        }
        check_ports().unwrap_or_else(|e| panic!("firmware {pid} gone but its ports held: {e}"));
        // Its folder stays (no destructor ran) until the next start sweeps it.
        let next = Sitl::start(&firmware(), SitlOptions::default()).expect("starts again");
        assert!(!Path::new(&dir).exists(), "stale folder {dir} not swept");
        drop(next);
    }
}

#[test]
#[ignore = "needs the Betaflight SITL: crates/betaflight/firmware-tests.sh"]
fn a_hung_or_exited_firmware_stops_the_bridge_in_bounded_time() {
    let _one = exclusive();
    let mut rig = Rig::start(Setup::default());
    let mut hands = Hands::default();
    rig.fly(0.5, &mut hands);
    let pid = rig.sitl.pid().unwrap();
    // Hang: stop it.
    // SAFETY: signalling our own child.
    unsafe { libc::kill(pid as i32, libc::SIGSTOP) };
    let t = Instant::now();
    let e = loop {
        if let Err(e) = rig.try_tick(&mut hands) {
            break e;
        }
        assert!(
            t.elapsed() < Duration::from_secs(10),
            "no error from a hung firmware"
        );
    };
    println!(
        "[process] firmware stopped (SIGSTOP): after {:.1} s: {e}",
        t.elapsed().as_secs_f64()
    );
    assert!(matches!(e, BridgeError::NoAnswer { .. }));
    // SAFETY: as above.
    unsafe { libc::kill(pid as i32, libc::SIGKILL) };
    assert!(wait_gone(pid, Duration::from_secs(3)));
    let end = Instant::now() + Duration::from_secs(3);
    while rig.sitl.is_running() && Instant::now() < end {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(!rig.sitl.is_running(), "reaped once it died");
}
