//! Where the vehicle talks MAVLink: endpoints in the URL form MAVSDK uses.
//!
//! - `udpout://HOST:PORT`: send to a client listening there (as PX4 SITL
//!   sends to 14540 and 14550), and answer it; the vehicle's own port is
//!   chosen by the system.
//! - `udpin://HOST:PORT`: listen there (`0.0.0.0` for every interface);
//!   answer, and stream telemetry to, whoever sends (up to
//!   [`MAX_UDP_PEERS`](crate::link::peers::MAX_UDP_PEERS) of them).
//! - `tcpin://HOST:PORT`: accept TCP connections there, each its own link.

use std::fmt;
use std::net::{SocketAddr, ToSocketAddrs};
use std::str::FromStr;

/// A MAVLink endpoint.
///
/// ```
/// use quatcopter_mavlink::Endpoint;
/// let e: Endpoint = "udpout://127.0.0.1:14540".parse().unwrap();
/// assert_eq!(e.to_string(), "udpout://127.0.0.1:14540");
/// let err = "udp://:14540".parse::<Endpoint>().unwrap_err();
/// assert!(err.contains("udpin://"), "{err}");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endpoint {
    /// Send to a listener at this address.
    UdpOut(SocketAddr),
    /// Listen at this address; answer whoever sends.
    UdpIn(SocketAddr),
    /// Accept TCP connections at this address.
    TcpIn(SocketAddr),
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UdpOut(a) => write!(f, "udpout://{a}"),
            Self::UdpIn(a) => write!(f, "udpin://{a}"),
            Self::TcpIn(a) => write!(f, "tcpin://{a}"),
        }
    }
}

const FORMS: &str = "udpout://HOST:PORT (send to a listener, as PX4 SITL does), \
udpin://HOST:PORT (listen; answer whoever sends) or tcpin://HOST:PORT (accept TCP connections)";

impl FromStr for Endpoint {
    type Err = String;

    /// Parses `scheme://host:port`; the error names the input and the
    /// valid forms.
    fn from_str(s: &str) -> Result<Self, String> {
        let Some((scheme, rest)) = s.split_once("://") else {
            return Err(format!("MAVLink endpoint `{s}` has no scheme; use {FORMS}"));
        };
        let make: fn(SocketAddr) -> Self = match scheme {
            "udpout" => Self::UdpOut,
            "udpin" => Self::UdpIn,
            "tcpin" => Self::TcpIn,
            other => {
                return Err(format!(
                    "MAVLink endpoint `{s}`: `{other}://` is not supported; use {FORMS}"
                ));
            }
        };
        let (host, port) = rest.rsplit_once(':').ok_or_else(|| {
            format!("MAVLink endpoint `{s}` has no port (`HOST:PORT`); use {FORMS}")
        })?;
        let port: u16 = port.parse().map_err(|_| {
            format!("MAVLink endpoint `{s}`: port `{port}` is not a number in 0..=65535")
        })?;
        let host = host.trim_start_matches('[').trim_end_matches(']');
        let host = if host.is_empty() { "0.0.0.0" } else { host };
        let addr = (host, port)
            .to_socket_addrs()
            .map_err(|e| format!("MAVLink endpoint `{s}`: host `{host}` does not resolve: {e}"))?
            .next()
            .ok_or_else(|| format!("MAVLink endpoint `{s}`: host `{host}` has no address"))?;
        if matches!(scheme, "udpout") && (addr.port() == 0 || addr.ip().is_unspecified()) {
            return Err(format!(
                "MAVLink endpoint `{s}`: udpout sends to a listener, so it needs its address and a port other than 0"
            ));
        }
        Ok(make(addr))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_forms() {
        assert_eq!(
            "udpin://0.0.0.0:14550".parse::<Endpoint>().unwrap(),
            Endpoint::UdpIn("0.0.0.0:14550".parse().unwrap())
        );
        assert_eq!(
            "tcpin://127.0.0.1:5760".parse::<Endpoint>().unwrap(),
            Endpoint::TcpIn("127.0.0.1:5760".parse().unwrap())
        );
        assert_eq!(
            "udpin://:14550".parse::<Endpoint>().unwrap(),
            Endpoint::UdpIn("0.0.0.0:14550".parse().unwrap())
        );
        assert!(matches!(
            "udpout://localhost:14540".parse::<Endpoint>().unwrap(),
            Endpoint::UdpOut(a) if a.port() == 14540
        ));
    }

    #[test]
    fn bad_forms_name_the_input() {
        for (bad, says) in [
            ("14540", "no scheme"),
            ("serial:///dev/ttyUSB0:57600", "not supported"),
            ("udpin://0.0.0.0", "no port"),
            ("udpin://0.0.0.0:99999", "port `99999`"),
            ("udpout://0.0.0.0:14540", "needs its address"),
            ("tcpin://no.such.host.invalid:1", "does not resolve"),
        ] {
            let e = bad.parse::<Endpoint>().unwrap_err();
            assert!(e.contains(bad) && e.contains(says), "{bad}: {e}");
        }
    }
}
