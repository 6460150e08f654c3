//! What the firmware needs from the machine: an executable, its fixed
//! ports free, a scratch folder of its own (and stale ones swept).

use std::fs;
use std::net::{Ipv4Addr, TcpListener, UdpSocket};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::sitl_error::SitlError;
use crate::wire::{RC_PORT, STATE_PORT, UART1_PORT};

static SCRATCH: AtomicU64 = AtomicU64::new(0);

/// Whether `exe` is an executable file.
///
/// # Errors
/// [`SitlError::Missing`] (with the install command), [`SitlError::NotExecutable`].
pub fn check_executable(exe: &Path) -> Result<(), SitlError> {
    let meta = fs::metadata(exe).map_err(|_| SitlError::Missing {
        path: exe.to_path_buf(),
    })?;
    if !meta.is_file() || meta.permissions().mode() & 0o111 == 0 {
        return Err(SitlError::NotExecutable {
            path: exe.to_path_buf(),
        });
    }
    Ok(())
}

/// Whether the firmware's fixed ports are free (by binding each briefly).
///
/// # Errors
/// [`SitlError::PortInUse`] naming the first port taken.
pub fn check_ports() -> Result<(), SitlError> {
    let any = Ipv4Addr::UNSPECIFIED;
    for (port, role) in [
        (STATE_PORT, "the SITL's state input"),
        (RC_PORT, "the SITL's RC input"),
    ] {
        UdpSocket::bind((any, port)).map_err(|_| SitlError::PortInUse {
            protocol: "UDP",
            port,
            role,
        })?;
    }
    TcpListener::bind((any, UART1_PORT)).map_err(|_| SitlError::PortInUse {
        protocol: "TCP",
        port: UART1_PORT,
        role: "the SITL's UART1: MSP and the CLI",
    })?;
    Ok(())
}

/// A new scratch folder under the system's temporary directory.
///
/// # Errors
/// [`SitlError::Scratch`].
pub fn scratch_dir() -> Result<PathBuf, SitlError> {
    let base = std::env::temp_dir();
    sweep_stale(&base);
    loop {
        let n = SCRATCH.fetch_add(1, Ordering::SeqCst);
        let dir = base.join(format!("quatcopter-betaflight-{}-{n}", std::process::id()));
        match fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(source) => return Err(SitlError::Scratch { path: dir, source }),
        }
    }
}

/// Removes the scratch folders of processes that no longer run (a parent
/// killed by a signal runs no destructor; its firmware died with it).
fn sweep_stale(base: &Path) {
    let Ok(entries) = fs::read_dir(base) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(rest) = name
            .to_str()
            .and_then(|n| n.strip_prefix("quatcopter-betaflight-"))
        else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<i32>().ok()) else {
            continue;
        };
        // kill(pid, 0) fails with ESRCH when no such process exists.
        // SAFETY: signal 0 only checks for existence.
        let gone = unsafe { libc::kill(pid, 0) } != 0
            && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH);
        if gone {
            let _ = fs::remove_dir_all(e.path());
        }
    }
}

/// The SITL executable of the `betaflight` Python package installed under
/// the environment `prefix` (a venv: `<prefix>/lib/python3.*/site-packages/
/// betaflight/firmware/obj/betaflight_*_SITL`), the newest name first.
#[must_use]
pub fn find_in_environment(prefix: &Path) -> Option<PathBuf> {
    let lib = prefix.join("lib");
    let mut hits: Vec<PathBuf> = fs::read_dir(&lib)
        .ok()?
        .flatten()
        .map(|e| e.path().join("site-packages/betaflight/firmware/obj"))
        .filter_map(|obj| fs::read_dir(obj).ok())
        .flat_map(|d| d.flatten().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("betaflight_") && n.ends_with("_SITL"))
                && check_executable(p).is_ok()
        })
        .collect();
    hits.sort();
    hits.pop()
}
