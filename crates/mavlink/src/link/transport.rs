//! The transports: UDP sockets and TCP connections, each a *link* with its
//! own peers. Receiving threads parse MAVLink 1 and 2 frames (bad CRCs,
//! unknown message ids, wrong lengths and bad enum values are skipped by
//! the parser) and queue them in the router thread's [`Inbox`]. A TCP
//! connection has a writer thread behind a bounded queue
//! ([`MAX_TCP_BACKLOG`]) that drops when a client stalls.

use std::io::{ErrorKind, Write};
use std::net::{SocketAddr, TcpListener, TcpStream, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::sync_channel;
use std::thread::JoinHandle;
use std::time::Duration;

use mavlink::dialects::common::MavMessage;
use mavlink::error::MessageReadError;
use mavlink::{MavHeader, MavlinkReader};

use crate::link::endpoint::Endpoint;
use crate::link::inbox::{Event, Inbox, Peer};
use crate::link::peers::Out;

/// A TCP connection's unsent frames, at most.
pub const MAX_TCP_BACKLOG: usize = 1024;
/// Receiving threads look at the stop flag this often.
const POLL: Duration = Duration::from_millis(50);

/// Parses every frame of `bytes` (one UDP datagram), skipping what does
/// not parse.
fn frames(bytes: &[u8], mut each: impl FnMut(MavHeader, MavMessage)) {
    let mut reader = MavlinkReader::new(bytes);
    loop {
        match reader.read_any_message::<MavMessage>() {
            Ok((h, m)) => each(h, m),
            Err(MessageReadError::Io(_)) => return,
            Err(MessageReadError::Parse(_)) => {}
        }
    }
}

/// The links opened at the start: their ways out, and the threads reading
/// them.
pub struct Opened {
    /// Fixed links (one per UDP endpoint), by link id.
    pub outs: Vec<(usize, Out)>,
    /// The addresses bound, in the endpoints' order.
    pub addrs: Vec<SocketAddr>,
    /// The reading and accepting threads.
    pub threads: Vec<JoinHandle<()>>,
}

/// Opens `endpoints` (UDP links get ids 0, 1, …; TCP connections later
/// ids from `next_id`).
///
/// # Errors
/// An endpoint that cannot be bound, naming it and why.
pub fn open<P: Send + 'static>(
    endpoints: &[Endpoint],
    inbox: &Inbox<P>,
    stop: &Arc<AtomicBool>,
    next_id: &Arc<AtomicUsize>,
) -> Result<Opened, String> {
    let mut outs = Vec::new();
    let mut addrs = Vec::new();
    let mut threads = Vec::new();
    for e in endpoints {
        let err =
            |what: &str, x: std::io::Error| format!("MAVLink endpoint `{e}`: cannot {what}: {x}");
        match *e {
            Endpoint::UdpIn(a) | Endpoint::UdpOut(a) => {
                let fixed = matches!(e, Endpoint::UdpOut(_)).then_some(a);
                let bind: SocketAddr = if fixed.is_some() {
                    if a.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" }
                        .parse()
                        .expect("an address")
                } else {
                    a
                };
                let socket = UdpSocket::bind(bind).map_err(|x| err("bind", x))?;
                socket
                    .set_read_timeout(Some(POLL))
                    .map_err(|x| err("set a timeout", x))?;
                addrs.push(
                    socket
                        .local_addr()
                        .map_err(|x| err("read its address", x))?,
                );
                let link = next_id.fetch_add(1, Ordering::Relaxed);
                let reader = socket.try_clone().map_err(|x| err("clone its socket", x))?;
                let (inbox, stop) = (inbox.clone(), Arc::clone(stop));
                threads.push(spawn("mavlink-udp", move || {
                    let mut buf = vec![0u8; 65_536];
                    while !stop.load(Ordering::Relaxed) {
                        match reader.recv_from(&mut buf) {
                            Ok((n, from)) => frames(&buf[..n], |h, m| {
                                inbox.frame(
                                    Peer {
                                        link,
                                        addr: Some(from),
                                    },
                                    h,
                                    m,
                                );
                            }),
                            Err(x)
                                if matches!(
                                    x.kind(),
                                    ErrorKind::WouldBlock
                                        | ErrorKind::TimedOut
                                        | ErrorKind::Interrupted
                                ) => {}
                            // ICMP "port unreachable" from a peer that left: keep going.
                            Err(_) => std::thread::sleep(Duration::from_millis(1)),
                        }
                    }
                })?);
                outs.push((
                    link,
                    Out::Udp {
                        socket,
                        fixed,
                        peers: Vec::new(),
                    },
                ));
            }
            Endpoint::TcpIn(a) => {
                let listener = TcpListener::bind(a).map_err(|x| err("listen", x))?;
                listener
                    .set_nonblocking(true)
                    .map_err(|x| err("set it non-blocking", x))?;
                addrs.push(
                    listener
                        .local_addr()
                        .map_err(|x| err("read its address", x))?,
                );
                let (inbox, stop, next_id) = (inbox.clone(), Arc::clone(stop), Arc::clone(next_id));
                threads.push(spawn("mavlink-tcp", move || {
                    let mut connections = Vec::new();
                    while !stop.load(Ordering::Relaxed) {
                        match listener.accept() {
                            Ok((stream, _)) => {
                                let link = next_id.fetch_add(1, Ordering::Relaxed);
                                if let Ok(t) = connection(stream, link, &inbox, &stop) {
                                    connections.push(t);
                                }
                            }
                            Err(_) => std::thread::sleep(POLL),
                        }
                        connections.retain(|t: &JoinHandle<()>| !t.is_finished());
                    }
                    for t in connections {
                        let _ = t.join();
                    }
                })?);
            }
        }
    }
    Ok(Opened {
        outs,
        addrs,
        threads,
    })
}

fn spawn(name: &str, f: impl FnOnce() + Send + 'static) -> Result<JoinHandle<()>, String> {
    std::thread::Builder::new()
        .name(name.into())
        .spawn(f)
        .map_err(|e| format!("cannot start a thread: {e}"))
}

/// Serves one TCP connection: a writer thread behind a bounded queue, and
/// this reading thread.
fn connection<P: Send + 'static>(
    stream: TcpStream,
    link: usize,
    inbox: &Inbox<P>,
    stop: &Arc<AtomicBool>,
) -> Result<JoinHandle<()>, String> {
    let _ = stream.set_nonblocking(false);
    let _ = stream.set_nodelay(true);
    stream
        .set_read_timeout(Some(POLL))
        .map_err(|e| e.to_string())?;
    let mut write = stream.try_clone().map_err(|e| e.to_string())?;
    let _ = write.set_write_timeout(Some(Duration::from_secs(2)));
    let (tx, rx) = sync_channel::<Vec<u8>>(MAX_TCP_BACKLOG);
    inbox.send(Event::Opened { link, writer: tx });
    let writer = spawn("mavlink-tcp-write", move || {
        for bytes in rx {
            if write.write_all(&bytes).is_err() {
                let _ = write.shutdown(std::net::Shutdown::Both);
                return;
            }
        }
    })?;
    let (inbox, stop) = (inbox.clone(), Arc::clone(stop));
    spawn("mavlink-tcp-read", move || {
        let mut reader = MavlinkReader::new(stream);
        while !stop.load(Ordering::Relaxed) {
            match reader.read_any_message::<MavMessage>() {
                Ok((h, m)) => inbox.frame(Peer { link, addr: None }, h, m),
                Err(MessageReadError::Parse(_)) => {}
                Err(MessageReadError::Io(x))
                    if matches!(
                        x.kind(),
                        ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                    ) => {}
                Err(MessageReadError::Io(_)) => break,
            }
        }
        let _ = reader.get_ref().shutdown(std::net::Shutdown::Both);
        inbox.send(Event::Closed { link });
        // The writer ends once the router drops its queue.
        let _ = writer.join();
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use mavlink::dialects::common::HEARTBEAT_DATA;

    #[test]
    fn a_datagram_of_garbage_and_frames_gives_the_frames() {
        let h = MavHeader {
            system_id: 255,
            component_id: 190,
            sequence: 7,
        };
        let mut bytes = vec![0xFD, 3, 0, 0, 1, 2, 3, 0xFF];
        mavlink::write_v2_msg(
            &mut bytes,
            h,
            &MavMessage::HEARTBEAT(HEARTBEAT_DATA::DEFAULT),
        )
        .unwrap();
        bytes.extend_from_slice(&[0xFE, 9, 1, 2, 3]);
        let mut ok = bytes.clone();
        // A bad CRC: the last byte flipped.
        let mut bad = Vec::new();
        mavlink::write_v2_msg(&mut bad, h, &MavMessage::HEARTBEAT(HEARTBEAT_DATA::DEFAULT))
            .unwrap();
        *bad.last_mut().unwrap() ^= 0xFF;
        ok.extend_from_slice(&bad);
        mavlink::write_v2_msg(&mut ok, h, &MavMessage::HEARTBEAT(HEARTBEAT_DATA::DEFAULT)).unwrap();
        let mut n = 0;
        frames(&ok, |hh, _| {
            assert_eq!(hh, h);
            n += 1;
        });
        assert_eq!(n, 2);
    }
}
