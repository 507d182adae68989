//! The WebSocket transport: one JSON object per text frame. One listener serves both the
//! WebSocket (a request that asks to upgrade) and plain HTTP GETs (the mission-control
//! page and its assets, embedded in the binary: [`crate::page`]).

use std::collections::HashMap;
use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use tungstenite::protocol::WebSocketConfig;
use tungstenite::{Message as Frame, WebSocket};

use crate::page;
use crate::protocol::{MAX_MESSAGE, ProtocolError, error};
use crate::session::{Conn, Session};
use crate::simulate::Simulator;

/// How many connections at once; one more is refused.
pub const MAX_CONNECTIONS: usize = 256;

/// How long a connection thread waits for a frame before it sends what others pushed.
const POLL: Duration = Duration::from_millis(2);

/// The largest frame read (bytes): 16 times the message limit.
const READ_LIMIT: usize = 16 * MAX_MESSAGE;

/// How long a client may take to send its HTTP request.
const HANDSHAKE: Duration = Duration::from_secs(5);

struct Shared<'s, 'a> {
    session: &'s Mutex<Session<'a>>,
    outboxes: Mutex<HashMap<Conn, Sender<String>>>,
    next: AtomicU64,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// How [`serve_listen_with`] serves, beside the protocol.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Options {
    /// Plays the robots itself ([`crate::simulate`]), its clock this many times the
    /// wall clock, from the first subscription until the mission is over.
    pub simulate: Option<f64>,
}

/// Serves `session` on `listener` until `stop` is set: a thread per connection (at most
/// [`MAX_CONNECTIONS`]), every frame answered in order on its connection, the pushes sent
/// to every subscribed connection; a plain GET gets the mission-control page. `log`
/// hears of connections and refusals.
pub fn serve_listen(
    session: &Mutex<Session<'_>>,
    listener: &TcpListener,
    stop: &AtomicBool,
    log: &(dyn Fn(&str) + Sync),
) -> io::Result<()> {
    serve_listen_with(session, listener, stop, log, Options::default())
}

/// [`serve_listen`], with `options` (a simulated robot stack).
pub fn serve_listen_with(
    session: &Mutex<Session<'_>>,
    listener: &TcpListener,
    stop: &AtomicBool,
    log: &(dyn Fn(&str) + Sync),
    options: Options,
) -> io::Result<()> {
    listener.set_nonblocking(true)?;
    let shared = Shared { session, outboxes: Mutex::new(HashMap::new()), next: AtomicU64::new(1) };
    lock(session).set_simulate(options.simulate);
    std::thread::scope(|scope| {
        if let Some(speed) = options.simulate {
            let shared = &shared;
            let conn = shared.next.fetch_add(1, Ordering::Relaxed);
            scope.spawn(move || {
                let deliver = |out: Vec<(Conn, String)>| {
                    let outboxes = lock(&shared.outboxes);
                    for (to, text) in out {
                        if let Some(tx) = outboxes.get(&to) {
                            let _ = tx.send(text);
                        }
                    }
                };
                Simulator::new(shared.session, conn, speed).run(stop, &deliver, log);
            });
        }
        while !stop.load(Ordering::Relaxed) {
            match listener.accept() {
                Ok((stream, peer)) => {
                    if lock(&shared.outboxes).len() >= MAX_CONNECTIONS {
                        log(&format!("{peer}: refused, {MAX_CONNECTIONS} connections already"));
                        continue;
                    }
                    let shared = &shared;
                    scope.spawn(move || {
                        if let Err(e) = connection(shared, stream, peer, stop, log) {
                            log(&format!("{peer}: {e}"));
                        }
                    });
                }
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                    std::thread::sleep(Duration::from_millis(5))
                }
                Err(e) => log(&format!("accept: {e}")),
            }
        }
    });
    Ok(())
}

/// The request head, peeked (not consumed): whether it asks for a WebSocket, and its
/// first line.
fn peek_head(stream: &TcpStream) -> io::Result<(bool, String)> {
    let started = Instant::now();
    let mut buf = [0u8; 8192];
    loop {
        let n = stream.peek(&mut buf)?;
        let head = String::from_utf8_lossy(&buf[..n]).to_string();
        if head.contains("\r\n\r\n") || n == buf.len() || n == 0 || started.elapsed() > HANDSHAKE {
            let lower = head.to_ascii_lowercase();
            let upgrade = lower.contains("upgrade: websocket");
            let first = head.lines().next().unwrap_or("").to_owned();
            return Ok((upgrade, first));
        }
        std::thread::sleep(Duration::from_millis(1));
    }
}

fn connection(
    shared: &Shared<'_, '_>,
    stream: TcpStream,
    peer: SocketAddr,
    stop: &AtomicBool,
    log: &(dyn Fn(&str) + Sync),
) -> io::Result<()> {
    stream.set_nonblocking(false)?;
    // A push and the ack after it are two small writes: without this, the second waits
    // for the client's delayed ack of the first (40 ms on Linux).
    stream.set_nodelay(true)?;
    stream.set_read_timeout(Some(HANDSHAKE))?;
    let (upgrade, first) = peek_head(&stream)?;
    if !upgrade {
        return plain_http(stream, &first);
    }
    // Frames up to READ_LIMIT are read and, over MAX_MESSAGE, refused as too large; a
    // larger one closes the connection (memory stays bounded).
    let config =
        WebSocketConfig::default().max_message_size(Some(READ_LIMIT)).max_frame_size(Some(READ_LIMIT));
    let mut ws =
        tungstenite::accept_with_config(stream, Some(config)).map_err(|e| io::Error::other(e.to_string()))?;
    ws.get_ref().set_read_timeout(Some(POLL))?;
    let conn = shared.next.fetch_add(1, Ordering::Relaxed);
    let (tx, rx) = mpsc::channel();
    lock(&shared.outboxes).insert(conn, tx);
    log(&format!("{peer}: connected as {conn}"));
    let result = frames(shared, &mut ws, conn, &rx, stop);
    lock(&shared.outboxes).remove(&conn);
    lock(shared.session).close(conn);
    log(&format!("{peer}: closed"));
    result
}

/// Answers a GET that does not ask for a WebSocket: the page's assets, else 404.
fn plain_http(mut stream: TcpStream, first: &str) -> io::Result<()> {
    let target = first.strip_prefix("GET ").and_then(|r| r.split(' ').next());
    let path = target.map(|t| t.split(['?', '#']).next().unwrap_or(t));
    let (status, kind, body) = match path.and_then(page::asset) {
        Some((kind, body)) => ("200 OK", kind, body),
        None => (
            "404 Not Found",
            "text/plain; charset=utf-8",
            "not found: the executive answers GET / (the mission-control page) and WebSocket upgrades\n",
        ),
    };
    // The request is read (bounded) so that closing does not reset the connection.
    let mut sink = [0u8; 8192];
    let _ = stream.read(&mut sink);
    let reply = format!(
        "HTTP/1.1 {status}\r\ncontent-type: {kind}\r\ncontent-length: {}\r\ncache-control: no-cache\r\nconnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(reply.as_bytes())?;
    stream.write_all(body.as_bytes())
}

fn frames(
    shared: &Shared<'_, '_>,
    ws: &mut WebSocket<TcpStream>,
    conn: Conn,
    rx: &Receiver<String>,
    stop: &AtomicBool,
) -> io::Result<()> {
    let other = |e: tungstenite::Error| io::Error::other(e.to_string());
    while !stop.load(Ordering::Relaxed) {
        while let Ok(text) = rx.try_recv() {
            ws.send(Frame::text(text)).map_err(other)?;
        }
        match ws.read() {
            Ok(Frame::Text(text)) => {
                let out = if text.len() > MAX_MESSAGE {
                    vec![(
                        conn,
                        error(None, &ProtocolError::TooLarge { size: text.len(), limit: MAX_MESSAGE })
                            .to_string(),
                    )]
                } else {
                    lock(shared.session).handle(conn, text.as_str())
                };
                // Sent under the outboxes' lock: pushes reach each connection in order.
                let outboxes = lock(&shared.outboxes);
                for (to, text) in out {
                    if to == conn {
                        ws.send(Frame::text(text)).map_err(other)?;
                    } else if let Some(tx) = outboxes.get(&to) {
                        let _ = tx.send(text);
                    }
                }
            }
            Ok(Frame::Binary(_)) => {
                let e = ProtocolError::NotJson {
                    line: 1,
                    column: 1,
                    message: "a binary frame: send text frames".into(),
                };
                ws.send(Frame::text(error(None, &e).to_string())).map_err(other)?;
            }
            Ok(Frame::Close(_)) => return Ok(()),
            Ok(_) => {}
            Err(tungstenite::Error::Io(e))
                if matches!(e.kind(), io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut) => {}
            Err(tungstenite::Error::ConnectionClosed | tungstenite::Error::AlreadyClosed) => return Ok(()),
            Err(e) => return Err(other(e)),
        }
    }
    Ok(())
}
