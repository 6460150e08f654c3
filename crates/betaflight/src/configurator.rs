//! Betaflight's CLI over the SITL's TCP UART: enter, send commands, save.
//!
//! What a working session needs, from the firmware's source (4.6.0):
//!
//! - **Enter with `#` alone, then wait for the prompt.** On an idle MSP
//!   port `#` only *requests* the CLI (`MSP_PENDING_CLI`), which opens
//!   after 100 ms (of the firmware's clock) without another byte
//!   (`mspProcessPendingRequest`, `msp/msp_serial.c` 440–446); any byte
//!   that arrives first cancels the request ("There are bytes incoming -
//!   abort pending request", `mspSerialProcess` 532–535) and is read as
//!   non-MSP data and dropped. So `#` followed at once by a command — or by
//!   a newline — opens no CLI and loses the command: the ARM range of the
//!   first trial was never stored (it read back as the empty 900–900 slot,
//!   `aux 0 0 0 900 900 0 0`), and with no ARM range Betaflight has no
//!   arm switch and no arming-disable flag to show for it (stick arming is
//!   off by default: `isUsingSticksToArm`, `fc/rc_controls.c` 416). This
//!   client sends `#`, waits for `\r\n# `, and only then sends a line, one
//!   line per prompt.
//! - **Errors are printed, not signalled**: `###ERROR IN <command>:
//!   …###` (`cliPrintErrorLinef`) or `UNKNOWN COMMAND`; this client turns
//!   them into [`FirmwareCliError::Rejected`] naming the command.
//! - **`save` reboots**, and a SITL reboot is `exit(0)` (`systemReset`,
//!   `sitl.c` 360–366): [`Configurator::save`] waits for the connection to
//!   close; the caller starts the process again ([`crate::sitl::Sitl`]),
//!   which loads `eeprom.bin` from its working folder. While the CLI is open
//!   Betaflight refuses to arm (`ARMING_DISABLED_CLI`, `cli.c` 6912), and
//!   leaving it (`exit`) reboots too: configure first, fly after.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use thiserror::Error;

/// The CLI's prompt, printed after entering and after every line.
const PROMPT: &[u8] = b"\r\n# ";
/// How long each `#` waits for the prompt before another is sent.
const ENTER_RETRY: Duration = Duration::from_secs(2);
/// Quiet time after a prompt-looking ending before the answer is taken as
/// complete (a listing may contain `\r\n# ` lines).
const SETTLE: Duration = Duration::from_millis(30);

/// What can go wrong in the CLI.
#[derive(Debug, Error)]
pub enum FirmwareCliError {
    /// The connection failed or broke.
    #[error("Betaflight CLI on {addr}: {what}: {source}")]
    Io {
        /// The firmware's address.
        addr: SocketAddr,
        /// What was being done.
        what: &'static str,
        /// The error.
        source: std::io::Error,
    },
    /// No prompt in time.
    #[error("Betaflight CLI on {addr}: no prompt within {after:?} after `{sent}` (got {got:?})")]
    Timeout {
        /// The firmware's address.
        addr: SocketAddr,
        /// What was sent last.
        sent: String,
        /// The wait.
        after: Duration,
        /// What came back meanwhile (its end).
        got: String,
    },
    /// The connection closed unexpectedly.
    #[error("Betaflight CLI on {addr}: the firmware closed the connection after `{sent}`")]
    Closed {
        /// The firmware's address.
        addr: SocketAddr,
        /// What was sent last.
        sent: String,
    },
    /// The firmware rejected a command.
    #[error("Betaflight CLI rejected `{command}`: {reply}")]
    Rejected {
        /// The command.
        command: String,
        /// The firmware's answer.
        reply: String,
    },
    /// A command that would end the session or has no single line.
    #[error("`{command}` is not sent as a CLI command: {why}")]
    NotACommand {
        /// The command.
        command: String,
        /// Why.
        why: &'static str,
    },
}

/// An open CLI session.
#[derive(Debug)]
pub struct Configurator {
    addr: SocketAddr,
    stream: TcpStream,
    timeout: Duration,
}

impl Configurator {
    /// Connects to `addr` and enters the CLI, waiting at most `timeout` for
    /// the connection and for each prompt after.
    ///
    /// # Errors
    /// [`FirmwareCliError::Io`], [`FirmwareCliError::Timeout`], [`FirmwareCliError::Closed`].
    pub fn enter(addr: SocketAddr, timeout: Duration) -> Result<Self, FirmwareCliError> {
        let io = |what, source| FirmwareCliError::Io { addr, what, source };
        let stream = TcpStream::connect_timeout(&addr, timeout).map_err(|e| io("connect", e))?;
        stream.set_nodelay(true).map_err(|e| io("set_nodelay", e))?;
        let mut c = Self {
            addr,
            stream,
            timeout: ENTER_RETRY,
        };
        // `#` again until the prompt comes: a `#` that arrives while the
        // firmware is still busy booting may be lost, and a second one only
        // renews the request.
        let deadline = Instant::now() + timeout;
        loop {
            c.stream.write_all(b"#").map_err(|e| io("write", e))?;
            match c.read_to_prompt("#") {
                Ok(_) => break,
                Err(FirmwareCliError::Timeout { .. })
                    if Instant::now() + ENTER_RETRY < deadline => {}
                Err(FirmwareCliError::Timeout { got, .. }) => {
                    return Err(FirmwareCliError::Timeout {
                        addr,
                        sent: "#".into(),
                        after: timeout,
                        got,
                    });
                }
                Err(e) => return Err(e),
            }
        }
        c.timeout = timeout;
        Ok(c)
    }

    /// Sends one command line and returns the firmware's answer (without
    /// the echo and the prompt).
    ///
    /// # Errors
    /// [`FirmwareCliError::Rejected`] when the firmware prints an error;
    /// [`FirmwareCliError::NotACommand`] for an empty or multi-line `command`,
    /// `save`, `exit` or a `#` (use [`Configurator::save`]); the I/O errors.
    pub fn command(&mut self, command: &str) -> Result<String, FirmwareCliError> {
        let line = command.trim();
        let not = |why| FirmwareCliError::NotACommand {
            command: command.to_string(),
            why,
        };
        if line.is_empty() || line.contains(['\n', '\r']) {
            return Err(not("one non-empty line per command"));
        }
        if line.contains('#') {
            return Err(not("`#` starts a comment in the CLI"));
        }
        let word = line.split_whitespace().next().unwrap_or("");
        if ["save", "exit", "reboot", "bl", "dfu", "defaults"].contains(&word) {
            return Err(not("it ends the session (reboots): use `save`"));
        }
        self.send(line)?;
        let reply = self.read_to_prompt(line)?;
        let reply = reply
            .strip_prefix(line)
            .unwrap_or(&reply)
            .trim()
            .to_string();
        if reply.contains("###ERROR") || reply.contains("UNKNOWN COMMAND") || reply.contains("ERR_")
        {
            return Err(FirmwareCliError::Rejected {
                command: line.to_string(),
                reply,
            });
        }
        Ok(reply)
    }

    /// Saves the settings: the firmware writes `eeprom.bin` and exits.
    /// Returns once it has closed the connection.
    ///
    /// # Errors
    /// [`FirmwareCliError::Timeout`] if it is still connected after the timeout.
    pub fn save(mut self) -> Result<(), FirmwareCliError> {
        self.send("save")?;
        let deadline = Instant::now() + self.timeout;
        let mut buf = [0u8; 4096];
        loop {
            match self.read_some(&mut buf, deadline, "save")? {
                0 => return Ok(()),
                _ => continue,
            }
        }
    }

    fn send(&mut self, line: &str) -> Result<(), FirmwareCliError> {
        let addr = self.addr;
        self.stream
            .write_all(format!("{line}\n").as_bytes())
            .map_err(|source| FirmwareCliError::Io {
                addr,
                what: "write",
                source,
            })
    }

    /// Bytes read (0: closed), or a timeout past `deadline`.
    fn read_some(
        &mut self,
        buf: &mut [u8],
        deadline: Instant,
        sent: &str,
    ) -> Result<usize, FirmwareCliError> {
        let addr = self.addr;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Err(FirmwareCliError::Timeout {
                    addr,
                    sent: sent.to_string(),
                    after: self.timeout,
                    got: String::new(),
                });
            }
            self.stream
                .set_read_timeout(Some(left))
                .map_err(|source| FirmwareCliError::Io {
                    addr,
                    what: "set_read_timeout",
                    source,
                })?;
            match self.stream.read(buf) {
                Ok(n) => return Ok(n),
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) => {}
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => return Ok(0),
                Err(source) => {
                    return Err(FirmwareCliError::Io {
                        addr,
                        what: "read",
                        source,
                    });
                }
            }
        }
    }

    fn read_to_prompt(&mut self, sent: &str) -> Result<String, FirmwareCliError> {
        let deadline = Instant::now() + self.timeout;
        let mut got = Vec::new();
        let mut buf = [0u8; 4096];
        loop {
            let n = match self.read_some(&mut buf, deadline, sent) {
                Ok(n) => n,
                Err(FirmwareCliError::Timeout {
                    addr, sent, after, ..
                }) => {
                    let tail = String::from_utf8_lossy(&got[got.len().saturating_sub(200)..]);
                    return Err(FirmwareCliError::Timeout {
                        addr,
                        sent,
                        after,
                        got: tail.into_owned(),
                    });
                }
                Err(e) => return Err(e),
            };
            if n == 0 {
                return Err(FirmwareCliError::Closed {
                    addr: self.addr,
                    sent: sent.to_string(),
                });
            }
            got.extend_from_slice(&buf[..n]);
            if got.ends_with(PROMPT) && self.quiet()? {
                got.truncate(got.len() - PROMPT.len());
                return Ok(String::from_utf8_lossy(&got).into_owned());
            }
        }
    }

    /// Whether nothing more arrives within [`SETTLE`].
    fn quiet(&mut self) -> Result<bool, FirmwareCliError> {
        let addr = self.addr;
        let io = |what, source| FirmwareCliError::Io { addr, what, source };
        self.stream
            .set_read_timeout(Some(SETTLE))
            .map_err(|e| io("set_read_timeout", e))?;
        let mut probe = [0u8; 1];
        match self.stream.peek(&mut probe) {
            Ok(n) => Ok(n == 0),
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                Ok(true)
            }
            Err(e) => Err(io("peek", e)),
        }
    }
}
