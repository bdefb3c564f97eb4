//! Decode throughput of the VESC, Vector Open Telemetry and NMEA decoders (bytes in →
//! samples out), against two baselines measured in the same run on the same bytes: a plain
//! copy (`copy_from_slice`) and a plain scan counting the sync byte (what `memchr` does).
//!
//! Run: `cargo bench -p firmware-core --bench decode_misc`. Each figure is the best of
//! several passes over a ~4 MB stream; MB = 10^6 bytes.
use std::hint::black_box;
use std::time::{Duration, Instant};

use firmware_core::sample::MotorConfig;
use firmware_core::stream::SampleSource;
use firmware_core::stream::nmea::NmeaDecoder;
use firmware_core::stream::vector::VectorDecoder;
use firmware_core::stream::vesc::VescDecoder;
use firmware_core::wire::nmea::{NmeaDate, NmeaRmc, NmeaVtg};
use firmware_core::wire::vector::VectorRepr;
use firmware_core::wire::vesc::values::{CURRENT_PAYLOAD_LEN, emit_packet};
use firmware_core::wire::vesc::{Payload, Values};

const TARGET: usize = 4_000_000;
const PASSES: usize = 7;

fn best<F: FnMut() -> u64>(mut f: F) -> (Duration, u64) {
    let mut best = Duration::MAX;
    let mut out = 0;
    for _ in 0..PASSES {
        let t = Instant::now();
        out = black_box(f());
        best = best.min(t.elapsed());
    }
    (best, out)
}

fn mbps(bytes: usize, d: Duration) -> f64 {
    bytes as f64 / d.as_secs_f64() / 1e6
}

fn vesc_stream() -> Vec<u8> {
    let mut p = [0u8; CURRENT_PAYLOAD_LEN];
    p[0] = 4;
    let Ok(Payload::GetValues(mut v)) = Payload::parse(&p) else {
        unreachable!()
    };
    let mut out = Vec::with_capacity(TARGET + 100);
    let mut buf = [0u8; 96];
    let mut i = 0i32;
    while out.len() < TARGET {
        v = Values {
            erpm: Some(30_000 + i % 5_000),
            v_in_x10: Some(223),
            current_in_x100: Some(850 + i % 100),
            ..v
        };
        let n = emit_packet(&Payload::GetValues(v), &mut buf).unwrap();
        out.extend_from_slice(&buf[..n]);
        i += 1;
    }
    out
}

fn vector_stream() -> Vec<u8> {
    let mut out = Vec::with_capacity(TARGET + 100);
    let mut buf = [0u8; 97];
    let mut i = 0u32;
    while out.len() < TARGET {
        let r = VectorRepr {
            timestamp_ms: i * 80,
            rpm: (9_000 + i % 1_000) as u16,
            ground_speed_kmh_x10: (400 + i % 100) as u16,
            sats: 9,
            pack_v_x100: 2_220,
            ..VectorRepr::default()
        };
        r.emit(&mut buf).unwrap();
        out.extend_from_slice(&buf);
        i += 1;
    }
    out
}

fn nmea_stream() -> Vec<u8> {
    let mut out = Vec::with_capacity(TARGET + 200);
    let mut buf = [0u8; 128];
    let mut i = 0u64;
    while out.len() < TARGET {
        let kn = 10.0 + (i % 500) as f64 / 100.0;
        let rmc = NmeaRmc {
            talker: *b"GN",
            time_s: Some((i % 86_400) as f64),
            valid: true,
            latitude_deg: Some(1.558_123),
            longitude_deg: Some(103.641_234),
            speed_knots: Some(kn),
            course_deg: Some(84.4),
            date: Some(NmeaDate {
                day: 12,
                month: 12,
                year2: 26,
            }),
            magvar_deg: None,
            mode: Some(b'A'),
            nav_status: None,
        };
        let n = rmc.emit(&mut buf).unwrap();
        out.extend_from_slice(&buf[..n]);
        let vtg = NmeaVtg {
            talker: *b"GN",
            course_true_deg: Some(84.4),
            course_magnetic_deg: None,
            speed_knots: Some(kn),
            speed_kmh: Some(kn * 1.852),
            mode: Some(b'A'),
        };
        let n = vtg.emit(&mut buf).unwrap();
        out.extend_from_slice(&buf[..n]);
        i += 1;
    }
    out
}

fn decode<D: SampleSource>(mut make: impl FnMut() -> D, bytes: &[u8]) -> (Duration, u64) {
    best(|| {
        let mut d = make();
        let mut n = 0u64;
        d.feed(bytes, &mut |s| {
            black_box(&s);
            n += 1;
        });
        d.flush(&mut |_| n += 1);
        n
    })
}

fn report(name: &str, sync: u8, bytes: &[u8], (t, samples): (Duration, u64)) {
    let mut dst = vec![0u8; bytes.len()];
    let (t_copy, _) = best(|| {
        dst.copy_from_slice(black_box(bytes));
        u64::from(dst[dst.len() / 2])
    });
    let (t_scan, _) = best(|| black_box(bytes).iter().filter(|&&b| b == sync).count() as u64);
    let (d, c, s) = (
        mbps(bytes.len(), t),
        mbps(bytes.len(), t_copy),
        mbps(bytes.len(), t_scan),
    );
    println!(
        "{name:<7} {:>9} B {samples:>7} samples  decode {d:>8.1} MB/s | copy {c:>8.1} MB/s (decode/copy {:.4}) | scan {s:>8.1} MB/s (decode/scan {:.3})",
        bytes.len(),
        d / c,
        d / s,
    );
}

fn main() {
    // `cargo test --benches` runs this too: keep that cheap
    if std::env::args().any(|a| a == "--test") {
        return;
    }
    let motor = MotorConfig::default();
    let v = vesc_stream();
    report("vesc", 0x02, &v, decode(|| VescDecoder::new(0, motor), &v));
    let v = vector_stream();
    report(
        "vector",
        0xB0,
        &v,
        decode(|| VectorDecoder::new(0, motor), &v),
    );
    let v = nmea_stream();
    report("nmea", b'$', &v, decode(|| NmeaDecoder::new(0, motor), &v));
}
