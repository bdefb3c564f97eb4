//! Serial port reader threads with reconnect and backoff.
//!
//! Rules (each tested with a pseudo-terminal pair):
//! 1. The first open must succeed, otherwise [`open_port`] returns an error naming the port
//!    (a typo in `--port` must fail fast, not wait forever).
//! 2. A read error, a hang-up or an end of stream after a successful open sends
//!    [`PortEvent::Lost`] and the thread tries to reopen the same path, waiting
//!    [`Backoff`] delays (50 ms doubling to 2 s) between attempts, until it succeeds
//!    ([`PortEvent::Reopened`]) or the session stops.
//! 3. Read timeouts are not errors: the thread polls every [`POLL_INTERVAL`] so it notices a
//!    stop request quickly.
//! 4. Every byte read is sent before the thread reacts to anything else, so no byte already
//!    read is lost.

use std::io::Read;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How often a reader wakes up to check for a stop request.
pub const POLL_INTERVAL: Duration = Duration::from_millis(20);

/// Error opening a port at the start of a session.
#[derive(Debug, thiserror::Error)]
#[error("cannot open serial port {path} at {baud} baud: {source}")]
pub struct OpenError {
    /// Port path.
    pub path: String,
    /// Requested baud rate.
    pub baud: u32,
    /// Underlying error.
    pub source: serialport::Error,
}

/// What a reader thread reports.
#[derive(Debug, Clone, PartialEq)]
pub enum PortEvent {
    /// Bytes arrived; `time_s` is the arrival time of the last byte (session clock).
    Data {
        /// Index of the port in the session.
        port: usize,
        /// Arrival time of the chunk's last byte, s.
        time_s: f64,
        /// The bytes, in order.
        bytes: Vec<u8>,
    },
    /// The port failed or vanished.
    Lost {
        /// Index of the port.
        port: usize,
        /// When it was noticed, s.
        time_s: f64,
        /// What happened.
        reason: String,
    },
    /// The port was opened again after [`PortEvent::Lost`].
    Reopened {
        /// Index of the port.
        port: usize,
        /// When, s.
        time_s: f64,
    },
}

/// Exponential backoff between reopen attempts.
#[derive(Debug, Clone)]
pub struct Backoff {
    initial: Duration,
    max: Duration,
    next: Duration,
}

impl Backoff {
    /// Start at `initial`, double each time, never above `max`.
    pub fn new(initial: Duration, max: Duration) -> Backoff {
        Backoff {
            initial,
            max,
            next: initial,
        }
    }

    /// The delay to wait now; the following one is twice as long (capped).
    pub fn next_delay(&mut self) -> Duration {
        let d = self.next;
        self.next = (self.next * 2).min(self.max);
        d
    }

    /// Back to the initial delay (after a successful open).
    pub fn reset(&mut self) {
        self.next = self.initial;
    }
}

impl Default for Backoff {
    fn default() -> Self {
        Backoff::new(Duration::from_millis(50), Duration::from_secs(2))
    }
}

/// Open `path` at `baud` (8N1, no flow control) with the reader's poll timeout.
pub fn open_port(path: &str, baud: u32) -> Result<Box<dyn serialport::SerialPort>, OpenError> {
    serialport::new(path, baud)
        .timeout(POLL_INTERVAL)
        .open()
        .map_err(|source| OpenError {
            path: path.to_owned(),
            baud,
            source,
        })
}

/// Start the reader thread for an already opened port.
///
/// The thread sends [`PortEvent`]s on `tx` until `stop` is set (or the receiver is gone)
/// and returns when it has stopped.
pub fn spawn_reader(
    index: usize,
    path: String,
    baud: u32,
    first: Box<dyn serialport::SerialPort>,
    epoch: Instant,
    tx: Sender<PortEvent>,
    stop: Arc<AtomicBool>,
) -> std::io::Result<JoinHandle<()>> {
    std::thread::Builder::new()
        .name(format!("serial-{index}"))
        .spawn(move || reader_loop(index, &path, baud, first, epoch, &tx, &stop))
}

fn reader_loop(
    index: usize,
    path: &str,
    baud: u32,
    first: Box<dyn serialport::SerialPort>,
    epoch: Instant,
    tx: &Sender<PortEvent>,
    stop: &AtomicBool,
) {
    let now = || epoch.elapsed().as_secs_f64();
    let mut port = Some(first);
    let mut backoff = Backoff::default();
    let mut buf = vec![0u8; 4096];
    while !stop.load(Ordering::Relaxed) {
        let Some(p) = port.as_mut() else {
            std::thread::sleep(backoff.next_delay());
            if stop.load(Ordering::Relaxed) {
                break;
            }
            if let Ok(p) = open_port(path, baud) {
                backoff.reset();
                port = Some(p);
                if tx
                    .send(PortEvent::Reopened {
                        port: index,
                        time_s: now(),
                    })
                    .is_err()
                {
                    return;
                }
            }
            continue;
        };
        match p.read(&mut buf) {
            Ok(0) => {
                port = None;
                let ev = PortEvent::Lost {
                    port: index,
                    time_s: now(),
                    reason: "end of stream".into(),
                };
                if tx.send(ev).is_err() {
                    return;
                }
            }
            Ok(n) => {
                let ev = PortEvent::Data {
                    port: index,
                    time_s: now(),
                    bytes: buf[..n].to_vec(),
                };
                if tx.send(ev).is_err() {
                    return;
                }
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::Interrupted
                        | std::io::ErrorKind::WouldBlock
                ) => {}
            Err(e) => {
                port = None;
                let ev = PortEvent::Lost {
                    port: index,
                    time_s: now(),
                    reason: e.to_string(),
                };
                if tx.send(ev).is_err() {
                    return;
                }
            }
        }
    }
}

/// Receive times of each byte of a chunk whose last byte arrived at `last_time_s`: bytes are
/// spread back at one byte time (10 bits at `baud`, 8N1) each, never before `not_before_s`
/// (the previous chunk's arrival), so times stay monotonic.
pub fn byte_times(
    last_time_s: f64,
    len: usize,
    baud: u32,
    not_before_s: f64,
) -> impl Iterator<Item = f64> {
    let byte_s = if baud > 0 {
        10.0 / f64::from(baud)
    } else {
        0.0
    };
    (0..len).map(move |i| {
        let back = (len - 1 - i) as f64 * byte_s;
        (last_time_s - back).max(not_before_s)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backoff_doubles_and_caps() {
        let mut b = Backoff::new(Duration::from_millis(50), Duration::from_millis(300));
        let d: Vec<u128> = (0..5).map(|_| b.next_delay().as_millis()).collect();
        assert_eq!(d, [50, 100, 200, 300, 300]);
        b.reset();
        assert_eq!(b.next_delay().as_millis(), 50);
    }

    #[test]
    fn byte_times_spread_back_at_baud() {
        // 115200 baud 8N1: one byte = 10/115200 s = 86.8 µs.
        let t: Vec<f64> = byte_times(1.0, 3, 115_200, 0.0).collect();
        assert!((t[2] - 1.0).abs() < 1e-12);
        assert!((t[1] - (1.0 - 10.0 / 115_200.0)).abs() < 1e-12);
        assert!((t[0] - (1.0 - 20.0 / 115_200.0)).abs() < 1e-12);
        // Never before the previous chunk.
        let c: Vec<f64> = byte_times(1.0, 3, 115_200, 0.99999).collect();
        assert_eq!(c[0], 0.99999);
    }

    /// Rules 2 and 4: unplug (the pty pair goes away) and replug (a new pair behind the same
    /// path, as a udev symlink would do) lose no byte written while the port was there.
    #[test]
    fn reconnects_after_unplug_and_loses_no_byte() {
        use serialport::{SerialPort, TTYPort};
        use std::io::Write;
        use std::sync::mpsc;

        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("ttyESC0");
        let (mut master, slave) = TTYPort::pair().expect("pty pair");
        std::os::unix::fs::symlink(slave.name().unwrap(), &link).unwrap();
        let path = link.to_str().unwrap().to_owned();
        let first = open_port(&path, 115_200).unwrap();
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let h = spawn_reader(0, path, 115_200, first, Instant::now(), tx, stop.clone()).unwrap();

        let recv_bytes = |rx: &mpsc::Receiver<PortEvent>, want: usize| {
            let mut got = Vec::new();
            while got.len() < want {
                match rx
                    .recv_timeout(Duration::from_secs(5))
                    .expect("data in time")
                {
                    PortEvent::Data { bytes, .. } => got.extend(bytes),
                    other => panic!("unexpected {other:?}"),
                }
            }
            got
        };
        master.write_all(&[1, 2, 3, 4, 5]).unwrap();
        assert_eq!(recv_bytes(&rx, 5), [1, 2, 3, 4, 5]);

        // Unplug: both ends of the pair go away.
        drop(master);
        drop(slave);
        let ev = rx.recv_timeout(Duration::from_secs(5)).expect("lost event");
        assert!(matches!(ev, PortEvent::Lost { port: 0, .. }), "{ev:?}");

        // Replug behind the same path.
        let (mut master2, slave2) = TTYPort::pair().expect("pty pair");
        std::fs::remove_file(&link).unwrap();
        std::os::unix::fs::symlink(slave2.name().unwrap(), &link).unwrap();
        let ev = rx
            .recv_timeout(Duration::from_secs(10))
            .expect("reopened event");
        assert!(matches!(ev, PortEvent::Reopened { port: 0, .. }), "{ev:?}");
        master2.write_all(&[6, 7, 8]).unwrap();
        assert_eq!(recv_bytes(&rx, 3), [6, 7, 8]);

        stop.store(true, Ordering::Relaxed);
        h.join().unwrap();
        drop(slave2);
    }

    #[test]
    fn open_error_names_the_port() {
        let Err(e) = open_port("/nonexistent/ttyWIG0", 115_200) else {
            panic!("opening a missing port must fail");
        };
        let msg = e.to_string();
        assert!(
            msg.contains("/nonexistent/ttyWIG0") && msg.contains("115200"),
            "{msg}"
        );
    }
}
