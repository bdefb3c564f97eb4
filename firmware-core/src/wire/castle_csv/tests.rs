//! Tests of the Castle Link CSV decoder on logs/castle/castle-link-datalog-sample-1.csv.
use super::*;
use std::string::ToString;
use std::vec;
use std::vec::Vec;

fn sample_file() -> Vec<u8> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../logs/castle/castle-link-datalog-sample-1.csv");
    std::fs::read(&p).unwrap()
}

fn decode(bytes: &[u8], chunk: usize) -> (Vec<CastleRecord>, CastleCsvReader) {
    let mut r = CastleCsvReader::new();
    let mut out = Vec::new();
    for c in bytes.chunks(chunk.max(1)) {
        r.feed(c, &mut |rec| out.push(*rec));
    }
    r.finish(&mut |rec| out.push(*rec));
    (out, r)
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    })
}

#[test]
fn sample_1_matches_the_reference_ranges() {
    // telemetry-formats.md §1.7, sample-1 (logs/castle/castle-link-datalog-sample-1.csv):
    // Throttle 0.915–1.918 ms, Power-Out 0–93.3 %, Voltage 44.4–49.2 V, Ripple 0–3.8 V,
    // Current 0–58.8 A, Temperature 47–99, Speed 0–89,156; sample time 0.500 s.
    // Row count (our reading of the file): 584 lines = 5 comments + header + flags + 577.
    let bytes = sample_file();
    let (recs, r) = decode(&bytes, bytes.len());
    assert!(r.errors().is_empty(), "{:?}", r.errors());
    assert_eq!(recs.len(), 577);
    assert_eq!(r.sessions_declared(), Some(1));
    assert_eq!(r.sessions_started(), 1);
    assert_eq!(r.sample_time_s(), Some(0.5));
    assert_eq!(r.enabled(), [true; 7]);
    let names: Vec<&str> = r.column_names().collect();
    assert_eq!(
        names,
        [
            "Throttle",
            "Power-Out",
            "Voltage",
            "Ripple",
            "Current",
            "Temperature",
            "Speed"
        ]
    );
    let round1 = |x: f64| libm::round(x * 10.0) / 10.0;
    let (a, b) = range(recs.iter().map(|r| r.throttle_ms.unwrap()));
    assert_eq!(
        (libm::round(a * 1000.0), libm::round(b * 1000.0)),
        (915.0, 1918.0)
    );
    let (a, b) = range(recs.iter().map(|r| r.power_out_pct.unwrap()));
    assert_eq!((a, round1(b)), (0.0, 93.3));
    let (a, b) = range(recs.iter().map(|r| r.voltage_v.unwrap()));
    assert_eq!((round1(a), round1(b)), (44.4, 49.2));
    let (a, b) = range(recs.iter().map(|r| r.ripple_v.unwrap()));
    assert_eq!((a, round1(b)), (0.0, 3.8));
    let (a, b) = range(recs.iter().map(|r| r.current_a.unwrap()));
    assert_eq!((a, b), (0.0, 58.8));
    let (a, b) = range(recs.iter().map(|r| r.temperature_c.unwrap()));
    assert_eq!((libm::round(a), libm::round(b)), (47.0, 99.0));
    let (a, b) = range(recs.iter().map(|r| r.speed_raw.unwrap()));
    assert_eq!((a, b), (0.0, 89_156.0));
    // First value row (line 8): 0.9153, 0.000, 49.23, 0.000, 0.0, 76.8, 0 at t = 0;
    // row 100 (line 108) at t = 50 s: 1.6755 ms, 72657 raw speed.
    assert_eq!(recs[0].line, 8);
    assert_eq!(recs[0].time_s, Some(0.0));
    assert_eq!(recs[0].voltage_v, Some(49.23));
    assert_eq!(recs[0].temperature_c, Some(76.8));
    assert_eq!(recs[100].time_s, Some(50.0));
    assert_eq!(recs[100].throttle_ms, Some(1.6755));
    assert_eq!(recs[100].speed_raw, Some(72_657.0));
    // 72657 eRPM on a 14-pole motor = 10379.57 RPM (if Speed is eRPM).
    let rpm = recs[100].rpm(&MotorConfig::default()).unwrap();
    assert!((rpm - 72_657.0 / 7.0).abs() < 1e-9);
    assert!((recs[100].throttle_fraction(1.0, 2.0).unwrap() - 0.6755).abs() < 1e-12);
    let s = r.stats();
    assert_eq!(
        (s.frames_accepted, s.frames_rejected, s.bytes_skipped),
        (584, 0, 0)
    );
    assert_eq!(s.bytes_in, bytes.len() as u64);
}

#[test]
fn chunking_and_crlf_do_not_matter() {
    let bytes = sample_file();
    let (whole, _) = decode(&bytes, bytes.len());
    let crlf: Vec<u8> = bytes
        .iter()
        .flat_map(|&b| {
            if b == b'\n' {
                vec![b'\r', b'\n']
            } else {
                vec![b]
            }
        })
        .collect();
    for chunk in [1, 7, 96, 4096] {
        assert_eq!(decode(&bytes, chunk).0, whole);
        assert_eq!(decode(&crlf, chunk).0, whole);
    }
}

#[test]
fn bad_rows_are_named_and_skipped() {
    let text = std::string::String::from_utf8(sample_file()).unwrap();
    let mut lines: Vec<std::string::String> = text.lines().map(Into::into).collect();
    lines[9] = lines[9].replacen("49.23", "49.2x", 1); // line 10
    lines[10] = "0.9153, 0.000".into(); // line 11
    lines[11] = "9".repeat(MAX_LINE + 10); // line 12
    let bytes = lines.join("\n").into_bytes();
    let (recs, r) = decode(&bytes, 13);
    assert_eq!(recs.len(), 574);
    assert_eq!(
        r.errors(),
        [
            CastleError::BadCell {
                line: 10,
                column: 2,
                name: "Voltage".try_into().unwrap()
            },
            CastleError::FieldCount {
                line: 11,
                expected: 7,
                got: 2
            },
            CastleError::LineTooLong { line: 12 },
        ]
    );
    assert!(r.errors()[0].to_string().contains("line 10"));
    assert_eq!(r.stats().frames_rejected, 3);
    // A file of value rows with no header: every line rejected, naming the header.
    let (recs, r) = decode(b"1.0, 2.0\n", 1);
    assert!(recs.is_empty());
    assert_eq!(
        r.errors(),
        [CastleError::Expected {
            line: 1,
            expected: "the column header line (Throttle, Power-Out, ...)"
        }]
    );
}

#[test]
fn second_session_restarts_the_clock_and_may_repeat_the_header() {
    let f = b"# Graph Data - 2 Sessions - Saved x\n# Start Of Session - Sample Time: 0.500\nThrottle, Voltage\nTrue, False\n1.5, 12.0\n1.6, 12.1\n# Start Of Session - Sample Time: 0.250\nThrottle, Voltage\nTrue, True\n1.7, 11.9\n# Start Of Session - Sample Time: 1.000\n1.8, 11.8\n";
    let (recs, r) = decode(f, 5);
    assert!(r.errors().is_empty(), "{:?}", r.errors());
    let got: Vec<_> = recs
        .iter()
        .map(|x| (x.session, x.index, x.time_s, x.throttle_ms, x.voltage_v))
        .collect();
    assert_eq!(
        got,
        [
            (0, 0, Some(0.0), Some(1.5), None), // Voltage disabled (False) in session 0
            (0, 1, Some(0.5), Some(1.6), None),
            (1, 0, Some(0.0), Some(1.7), Some(11.9)),
            (2, 0, Some(0.0), Some(1.8), Some(11.8)),
        ]
    );
    assert_eq!(r.sessions_declared(), Some(2));
}

#[test]
fn random_bytes_never_panic() {
    use proptest::prelude::*;
    proptest!(ProptestConfig::with_cases(64), |(bytes in proptest::collection::vec(any::<u8>(), 0..2000))| {
        let mut r = CastleCsvReader::new();
        r.feed(&bytes, &mut |_| {});
        r.finish(&mut |_| {});
        prop_assert_eq!(r.stats().bytes_in, bytes.len() as u64);
    });
}
