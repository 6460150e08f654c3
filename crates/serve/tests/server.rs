//! The server against real clients (tokio-tungstenite, raw TCP): the API
//! does what the page does, bad requests are answered with what is wrong,
//! and the server keeps flying and answering through 10 000 malformed
//! messages, clients killed mid-stream, 20 viewers coming and going and a
//! viewer that stalls.

use std::io::{Read, Write};
use std::net::{IpAddr, Ipv4Addr, SocketAddr, TcpStream};
use std::time::Duration;

use futures_util::{SinkExt, StreamExt};
use quatcopter_serve::{Server, ServerConfig};
use quatcopter_world::{Pacing, World};
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;

type Ws =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

async fn start(scenario: &str, pacing: Pacing) -> SocketAddr {
    let source = quatcopter_files::Source::builtin(scenario).unwrap();
    let parsed = quatcopter_scenario::parse(&source.text, &source.label).unwrap();
    let server = Server::bind(ServerConfig {
        world: World::new(scenario, parsed),
        folders: Vec::new(),
        bind: IpAddr::V4(Ipv4Addr::LOCALHOST),
        port: 0,
        pacing,
    })
    .await
    .unwrap();
    let addr = server.addr;
    tokio::spawn(server.run());
    addr
}

/// One HTTP/1.1 exchange over a fresh connection: status and body.
fn http(addr: SocketAddr, method: &str, path: &str, body: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    let text = String::from_utf8_lossy(&out).into_owned();
    let status = text
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = text
        .split_once("\r\n\r\n")
        .map_or("", |(_, b)| b)
        .to_owned();
    (status, body)
}

async fn get(addr: SocketAddr, path: &'static str) -> (u16, String) {
    tokio::task::spawn_blocking(move || http(addr, "GET", path, ""))
        .await
        .unwrap()
}

async fn post(addr: SocketAddr, body: String) -> (u16, Value) {
    let (status, text) =
        tokio::task::spawn_blocking(move || http(addr, "POST", "/api/command", &body))
            .await
            .unwrap();
    (status, serde_json::from_str(&text).unwrap_or(Value::Null))
}

async fn state(addr: SocketAddr) -> Value {
    let (status, body) = get(addr, "/api/state").await;
    assert_eq!(status, 200, "{body}");
    serde_json::from_str::<Value>(&body).unwrap()["state"].clone()
}

async fn connect(addr: SocketAddr) -> Ws {
    tokio_tungstenite::connect_async(format!("ws://{addr}/ws"))
        .await
        .unwrap()
        .0
}

/// The next message of `kind` (`snapshot`, `scene`, `reply`).
async fn next(ws: &mut Ws, kind: &str) -> Value {
    let deadline = std::time::Instant::now() + Duration::from_secs(30);
    loop {
        assert!(
            std::time::Instant::now() < deadline,
            "no {kind} within 30 s"
        );
        let m = tokio::time::timeout(Duration::from_secs(10), ws.next())
            .await
            .expect("a message within 10 s")
            .expect("the stream goes on")
            .unwrap();
        if let Message::Text(t) = m {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            if v["type"] == kind {
                return v;
            }
        }
    }
}

async fn ask(ws: &mut Ws, request: Value) -> Value {
    ws.send(Message::Text(request.to_string().into()))
        .await
        .unwrap();
    next(ws, "reply").await
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn api_does_what_the_page_does() {
    let addr = start("hover", Pacing::Fastest).await;
    let mut ws = connect(addr).await;
    let scene = next(&mut ws, "scene").await;
    assert_eq!(scene["scenario"], "hover");
    assert!(scene["vehicle"]["arm"][0].as_f64().unwrap() > 0.0);
    let s = next(&mut ws, "snapshot").await;
    assert_eq!(s["scenario"], "hover");

    // Go somewhere; read the arrival back.
    let r = ask(
        &mut ws,
        json!({"id": 1, "command": "go_to", "position": [2.0, 1.0, 3.0]}),
    )
    .await;
    assert_eq!(r["ok"], true, "{r}");
    assert_eq!(r["id"], 1);
    let mut arrived = false;
    for _ in 0..600 {
        // Asked on the WebSocket, which is read meanwhile (a viewer that
        // stops reading for 10 s is dropped).
        let s = ask(&mut ws, json!({"command": "state"})).await["state"].clone();
        let p: Vec<f64> = serde_json::from_value(s["vehicle"]["position_i"].clone()).unwrap();
        let e = ((p[0] - 2.0).powi(2) + (p[1] - 1.0).powi(2) + (p[2] - 3.0).powi(2)).sqrt();
        if s["mode"]["mode"] == "hold" && e < 0.05 {
            arrived = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert!(arrived, "never arrived");

    // Pause: the clock stops.
    let r = ask(&mut ws, json!({"command": "pause"})).await;
    assert_eq!(r["ok"], true);
    let t0 = state(addr).await["time"].as_f64().unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert_eq!(state(addr).await["time"].as_f64().unwrap(), t0);

    // A command names its vehicle (default: the first), by index or name;
    // the snapshot lists the world's vehicles.
    let r = ask(&mut ws, json!({"command": "hold", "vehicle": 0})).await;
    assert_eq!(r["ok"], true, "{r}");
    let first = state(addr).await["vehicles"][0]["name"].clone();
    assert_eq!(state(addr).await["vehicles"][0]["pilot"], "autopilot");
    let r = ask(&mut ws, json!({"command": "hold", "vehicle": first})).await;
    assert_eq!(r["ok"], true, "{r}");
    for bad in [json!("nope"), json!(3), json!([1])] {
        let r = ask(&mut ws, json!({"command": "hold", "vehicle": bad})).await;
        assert_eq!(r["ok"], false, "{r}");
        assert_eq!(r["error"]["field"], "vehicle", "{r}");
        assert_eq!(r["error"]["command"], "hold", "{r}");
    }

    // A gain, set and read back.
    let r = ask(
        &mut ws,
        json!({"command": "set_parameter", "name": "K_pt", "value": 0.5}),
    )
    .await;
    assert_eq!(r["ok"], true, "{r}");
    let (status, body) = get(addr, "/api/parameters").await;
    assert_eq!(status, 200);
    let p: Value = serde_json::from_str(&body).unwrap();
    let kpt = p["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "K_pt.y")
        .unwrap()["value"]
        .clone();
    assert_eq!(kpt, 0.5);

    // Step in lockstep: exactly the ticks asked.
    ask(&mut ws, json!({"command": "lockstep"})).await;
    let tick0 = state(addr).await["tick"].as_u64().unwrap();
    let r = ask(&mut ws, json!({"command": "step", "ticks": 123})).await;
    assert_eq!(r["reply"], "stepped");
    assert_eq!(r["tick"], tick0 + 123);

    // Downloads: the columns `run` writes, then the replay.
    let (status, csv) = get(addr, "/api/log.csv").await;
    assert_eq!(status, 200);
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header.split(',').collect::<Vec<_>>(),
        quatcopter_files::log::COLUMNS
    );
    assert!(csv.lines().count() > 10);
    let (status, html) = get(addr, "/api/replay.html").await;
    assert_eq!(status, 200);
    assert!(html.starts_with("<!DOCTYPE html>"));

    // Another scenario.
    // The new scene comes before the first snapshot of the new scenario
    // (and so, here, before the reply).
    ws.send(Message::Text(
        json!({"command": "load_scenario", "name": "paper-loop"})
            .to_string()
            .into(),
    ))
    .await
    .unwrap();
    let (mut scene, mut reply) = (None, None);
    while reply.is_none() {
        let m = ws.next().await.unwrap().unwrap();
        if let Message::Text(t) = m {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            match v["type"].as_str() {
                Some("scene") => scene = Some(v),
                Some("snapshot") if v["scenario"] == "paper-loop" => assert!(scene.is_some()),
                Some("reply") => reply = Some(v),
                _ => {}
            }
        }
    }
    assert_eq!(reply.unwrap()["ok"], true);
    assert_eq!(scene.unwrap()["scenario"], "paper-loop");
    let r = ask(&mut ws, json!({"command": "load_scenario", "name": "nope"})).await;
    assert_eq!(r["ok"], false);
    assert!(
        r["error"]["message"]
            .as_str()
            .unwrap()
            .contains("paper-circle"),
        "{r}"
    );

    // A second viewer sees the same vehicle.
    let mut other = connect(addr).await;
    let a = next(&mut other, "snapshot").await;
    assert_eq!(a["scenario"], "paper-loop");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_requests_say_what_is_wrong() {
    let addr = start("hover", Pacing::RealTime { speed: 1.0 }).await;
    for (body, field, says) in [
        ("{", "request", "not JSON"),
        ("[1, 2]", "request", "JSON object"),
        (r#"{"cmd": "pause"}"#, "request", "\"command\""),
        (
            r#"{"command": "fly_away"}"#,
            "request",
            "unknown variant `fly_away`",
        ),
        (r#"{"command": "speed", "speed": 50}"#, "speed", "[0.1, 10]"),
        (
            r#"{"command": "speed", "speed": "NaN"}"#,
            "request",
            "invalid type",
        ),
        (
            r#"{"command": "go_to", "position": [1, 2]}"#,
            "request",
            "length 3",
        ),
        (
            r#"{"command": "go_to", "position": [1e9, 0, 1]}"#,
            "position[0]",
            "[-10000, 10000]",
        ),
        (
            r#"{"command": "go_to", "position": [0, 0, 1], "speed": -1}"#,
            "speed",
            "(0, 20]",
        ),
        (
            r#"{"command": "rotor_health", "rotor": 7, "health": 0}"#,
            "rotor",
            "1, 2, 3 or 4",
        ),
        (
            r#"{"command": "set_parameter", "name": "K_zz", "value": 1}"#,
            "K_zz",
            "known",
        ),
        (
            r#"{"command": "step", "ticks": 0}"#,
            "ticks",
            "[1, 10000000]",
        ),
        (r#"{"command": "load_scenario"}"#, "name", "scenario"),
    ] {
        let (status, v) = post(addr, body.to_owned()).await;
        assert_eq!(status, 400, "{body}: {v}");
        assert_eq!(v["ok"], false);
        assert_eq!(v["error"]["field"], field, "{body}: {v}");
        let m = v["error"]["message"].as_str().unwrap();
        assert!(m.contains(says), "{body}: {m}");
    }
    // The flight went on.
    let t0 = state(addr).await["time"].as_f64().unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert!(state(addr).await["time"].as_f64().unwrap() > t0);
    assert_eq!(state(addr).await["status"]["name"], "ok");
}

/// A small deterministic generator (xorshift64*), for garbage.
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }

    /// A malformed or random request: garbage, broken JSON, wrong shapes,
    /// unknown commands, bad values.
    fn request(&mut self) -> String {
        let commands = [
            "pause",
            "play",
            "go_to",
            "speed",
            "step",
            "set_parameter",
            "wind",
            "push",
            "rotor_health",
            "velocity",
            "load_scenario",
            "gust",
            "nonsense",
        ];
        let values = [
            "null",
            "\"NaN\"",
            "1e999",
            "-1",
            "[]",
            "{}",
            "\"x\"",
            "[1,2,3,4]",
            "true",
            "1e308",
            "[\"a\",1,2]",
            "-0",
        ];
        match self.next() % 6 {
            0 => {
                let n = (self.next() % 200) as usize;
                String::from_utf8_lossy(&self.bytes(n)).into_owned()
            }
            1 => {
                let c = commands[(self.next() % commands.len() as u64) as usize];
                format!(r#"{{"command": "{c}", "#)
            }
            2 => format!("[{}]", self.next()),
            3 => {
                let c = commands[(self.next() % commands.len() as u64) as usize];
                let v = values[(self.next() % values.len() as u64) as usize];
                let key = [
                    "position", "speed", "ticks", "name", "value", "mean", "rotor", "x",
                ][(self.next() % 8) as usize];
                format!(r#"{{"command": "{c}", "{key}": {v}}}"#)
            }
            4 => {
                let v = values[(self.next() % values.len() as u64) as usize];
                format!(r#"{{"command": {v}}}"#)
            }
            _ => "{\"command\":\"go_to\",\"position\":[0,0,\u{0}]}".to_owned(),
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn keeps_serving_through_garbage_kills_and_crowds() {
    let addr = start("hover", Pacing::RealTime { speed: 1.0 }).await;
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);

    // 10 000 malformed or random WebSocket messages (text and binary), each
    // answered; the flight goes on.
    let mut ws = connect(addr).await;
    let (mut tx, mut rx) = ws.split();
    let mut messages = Vec::new();
    for i in 0..10_000 {
        messages.push(if i % 10 == 9 {
            Message::Binary(noise.bytes(64).into())
        } else {
            Message::Text(noise.request().into())
        });
    }
    let count = messages.len();
    let sender = tokio::spawn(async move {
        for m in messages {
            tx.send(m).await.unwrap();
        }
        tx
    });
    let mut replies = 0;
    let mut refused = 0;
    while replies < count {
        let m = tokio::time::timeout(Duration::from_secs(20), rx.next())
            .await
            .expect("answers keep coming")
            .unwrap()
            .unwrap();
        if let Message::Text(t) = m {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            if v["type"] == "reply" {
                replies += 1;
                if v["ok"] == false {
                    refused += 1;
                    assert!(!v["error"]["message"].as_str().unwrap().is_empty());
                }
            }
        }
    }
    let tx = sender.await.unwrap();
    ws = tx.reunite(rx).unwrap();
    eprintln!(
        "{count} messages: {refused} refused with a reason, {} done",
        count - refused
    );
    assert!(refused > 9_000);
    // 2 000 malformed HTTP exchanges: garbage bytes, bad bodies.
    let garbage: Vec<Vec<u8>> = (0..1000)
        .map(|_| {
            let n = 1 + (noise.next() % 300) as usize;
            noise.bytes(n)
        })
        .collect();
    let bodies: Vec<String> = (0..1000).map(|_| noise.request()).collect();
    tokio::task::spawn_blocking(move || {
        for g in garbage {
            if let Ok(mut s) = TcpStream::connect(addr) {
                let _ = s.set_read_timeout(Some(Duration::from_millis(200)));
                let _ = s.write_all(&g);
                let _ = s.write_all(b"\r\n\r\n");
                let mut sink = [0u8; 256];
                let _ = s.read(&mut sink);
            }
        }
        for b in bodies {
            let (status, _) = http(addr, "POST", "/api/command", &b);
            assert!(status == 200 || status == 400, "{status} for {b:?}");
        }
    })
    .await
    .unwrap();

    // Whatever got through (a pause, a scenario, a speed), fly on at speed 1.
    let r = ask(&mut ws, json!({"command": "speed", "speed": 1.0})).await;
    assert_eq!(r["ok"], true);
    let r = ask(&mut ws, json!({"command": "play"})).await;
    assert_eq!(r["ok"], true);

    // Clients killed mid-stream: 20 WebSockets dropped without a close.
    for _ in 0..20 {
        let mut c = connect(addr).await;
        next(&mut c, "snapshot").await;
        drop(c);
    }
    // 20 viewers connecting, watching, leaving.
    let mut viewers = Vec::new();
    for _ in 0..20 {
        viewers.push(connect(addr).await);
    }
    for v in &mut viewers {
        next(v, "snapshot").await;
    }
    for mut v in viewers {
        v.close(None).await.unwrap();
    }

    // A viewer that never reads does not hold the flight back: the clock
    // keeps real time while another watches.
    let _stalled = connect(addr).await;
    let t0 = state(addr).await["time"].as_f64().unwrap();
    let wall = std::time::Instant::now();
    let mut watcher = connect(addr).await;
    let mut frames = 0;
    while wall.elapsed() < Duration::from_secs(2) {
        next(&mut watcher, "snapshot").await;
        frames += 1;
    }
    let t1 = state(addr).await["time"].as_f64().unwrap();
    eprintln!("{frames} frames in 2 s, the clock {t0} s -> {t1} s");
    assert!(frames > 20, "{frames} frames in 2 s");
    assert!(t1 - t0 > 1.0, "the clock advanced {} s in 2 s", t1 - t0);

    // Still answering, still flying.
    let r = ask(&mut ws, json!({"command": "hold"})).await;
    assert_eq!(r["ok"], true, "{r}");
    let (status, _) = get(addr, "/").await;
    assert_eq!(status, 200);
    assert_eq!(state(addr).await["status"]["name"], "ok");
}
