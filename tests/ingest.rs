//! End-to-end tests of `wigbench ingest`: the real binary reads a pseudo-terminal fed by a
//! paced writer (real timing at 115200 baud: 10-byte KISS frames every 4 ms), survives an
//! unplug/replug of the port, stops on SIGTERM, and the MCAP it leaves holds every frame that
//! was written (read back with the Rust `mcap` reader).

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use firmware_core::wire::kiss::TelemetryRepr;
use serialport::{SerialPort, TTYPort};
use wigbench::recording::RawMessage;

fn frame(k: u16) -> [u8; 10] {
    // 12.60 V, 1.00 A, k mAh, eRPM/100 = 100 + k (a changing, plausible frame).
    let r = TelemetryRepr {
        temperature_raw: 30,
        voltage_raw: 1260,
        current_raw: 100,
        consumption_mah: k,
        erpm_div100: 100 + k,
    };
    let mut b = [0u8; 10];
    r.emit(&mut b).unwrap();
    b
}

/// Write frames `range` to `master`, one every 4 ms (a pty ignores baud: pace by hand).
fn paced(master: &mut TTYPort, range: std::ops::Range<u16>, written: &mut Vec<u8>) {
    for k in range {
        let f = frame(k);
        master.write_all(&f).unwrap();
        written.extend_from_slice(&f);
        std::thread::sleep(Duration::from_millis(4));
    }
}

#[test]
fn live_ingest_survives_replug_and_sigterm_keeps_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("ttyESC0");
    let mcap = dir.path().join("bench.mcap");
    let csv = dir.path().join("bench.csv");
    // The child is started before any pseudo-terminal exists in this process: pty file
    // descriptors are inherited by a child, and an inherited master would keep the port
    // alive after the "unplug". `--wait-for-ports` lets ingest start before the ESC is there.
    let mut child = Command::new(env!("CARGO_BIN_EXE_wigbench"))
        .args(["ingest", "--input"])
        .arg(format!("kiss:0={}@115200", link.display()))
        .args([
            "--poles",
            "14",
            "--status-interval",
            "0.2",
            "--wait-for-ports",
            "10s",
            "-o",
        ])
        .arg(&mcap)
        .arg("--csv")
        .arg(&csv)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let (mut master, slave) = TTYPort::pair().unwrap();
    std::os::unix::fs::symlink(slave.name().unwrap(), &link).unwrap();
    // Let it open the port.
    std::thread::sleep(Duration::from_millis(500));
    let mut written = Vec::new();
    paced(&mut master, 0..100, &mut written);
    std::thread::sleep(Duration::from_millis(200));

    // Unplug, wait, replug behind the same path.
    drop(master);
    drop(slave);
    std::thread::sleep(Duration::from_millis(300));
    let (mut master2, slave2) = TTYPort::pair().unwrap();
    std::fs::remove_file(&link).unwrap();
    std::os::unix::fs::symlink(slave2.name().unwrap(), &link).unwrap();
    // The reader retries with backoff (50 ms doubling to 2 s): give it time to reopen.
    std::thread::sleep(Duration::from_millis(2500));
    paced(&mut master2, 100..200, &mut written);
    std::thread::sleep(Duration::from_millis(300));

    // SIGTERM, as a service manager would send.
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let t0 = Instant::now();
    let out = loop {
        if let Some(_status) = child.try_wait().unwrap() {
            break child.wait_with_output().unwrap();
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "ingest did not stop on SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    drop(slave2);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}: {stderr}", out.status);
    assert!(stderr.contains("interrupted"), "{stderr}");

    let data = std::fs::read(&mcap).unwrap();
    let mut raw = Vec::new();
    let mut esc = Vec::new();
    let mut events = Vec::new();
    for m in mcap::MessageStream::new(&data).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.channel.message_encoding, "json");
        assert_eq!(m.channel.schema.as_ref().unwrap().encoding, "jsonschema");
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        match m.channel.topic.as_str() {
            "/raw/kiss0" => {
                let r: RawMessage = serde_json::from_value(v).unwrap();
                raw.extend(r.bytes().unwrap());
            }
            "/esc/0" => esc.push(v),
            "/ingest/events" => events.push(v["event"].as_str().unwrap().to_owned()),
            t => panic!("unexpected topic {t}"),
        }
    }
    assert_eq!(events, ["lost", "reopened"], "{stderr}");
    // Every byte written was recorded raw, and every frame was decoded once.
    assert_eq!(raw.len(), written.len(), "{stderr}");
    assert_eq!(raw, written);
    assert_eq!(esc.len(), 200, "{stderr}");
    for (k, v) in esc.iter().enumerate() {
        assert_eq!(v["consumption_mah"].as_f64(), Some(k as f64));
        // eRPM/100 = 100 + k -> RPM = (100 + k)·100 / 7 at 14 poles.
        let rpm = v["rpm"].as_f64().unwrap();
        assert!((rpm - (100.0 + k as f64) * 100.0 / 7.0).abs() < 1e-9);
    }
    assert_eq!(events, ["lost", "reopened"]);
    let csv_text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(csv_text.lines().count(), 201);
}

#[test]
fn missing_port_is_a_clear_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_wigbench"))
        .args([
            "ingest",
            "--input",
            "kiss:0=/nonexistent/ttyWIG9",
            "--duration",
            "1s",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("/nonexistent/ttyWIG9") && e.contains("115200"),
        "{e}"
    );
}
