//! Bidirectional DShot: the vectors of telemetry-formats.md §5 and
//! `testdata/vectors/esc/derived-other.hex.txt` lines 16-21 (derived, not captured), plus
//! exhaustive round trips over all 4096 values.
use firmware_core::sample::{MotorConfig, Protocol};
use firmware_core::wire::WireError;
use firmware_core::wire::dshot::{
    DshotDecoder, DshotTelemetry, FrozenDetector, TelemetryWord, gcr_decode, gcr_encode,
    gcr_from_edge_times, gcr_from_run_lengths,
};

#[test]
fn erpm_vector_b51() {
    // derived-other.hex.txt lines 17-18: value 0xB51 (E=5, M=337) -> word 0xB510, GCR 0x5D779,
    // period 10784 us -> 5564 eRPM -> 795 rpm at 14 poles (the AM32#406 frozen value).
    assert_eq!(gcr_decode(0x5D779), Ok(0xB510));
    let w = TelemetryWord::from_gcr(0x5D779).unwrap();
    assert_eq!((w.value(), w.check()), (0xB51, 0x0));
    let t = DshotTelemetry::parse(&w).unwrap();
    assert_eq!(t, DshotTelemetry::Erpm { period_us: 10_784 });
    let erpm = t.erpm().unwrap();
    assert_eq!(erpm.round(), 5_564.0);
    let rpm = MotorConfig::default().mechanical_rpm(erpm).unwrap();
    assert_eq!(rpm.round(), 795.0);
    assert_eq!(TelemetryWord::from_value(0xB51).gcr(), 0x5D779);
    assert_eq!(t.emit(), Ok(w));
}

#[test]
fn erpm_vector_5f4() {
    // derived-other.hex.txt line 19: 0x5F4 (E=2, M=500) -> 0x5F41 / 0xABFBB / 2000 us / 30000 eRPM.
    let w = TelemetryWord::from_gcr(0xABFBB).unwrap();
    assert_eq!(w.word(), 0x5F41);
    let t = DshotTelemetry::parse(&w).unwrap();
    assert_eq!(t, DshotTelemetry::Erpm { period_us: 2_000 });
    assert_eq!(t.erpm(), Some(30_000.0));
    // Betaflight keeps eRPM/100 = (600000 + 1000) / 2000 = 300.
    assert_eq!(t.erpm_centi_bf(), Some(300));
    assert_eq!(gcr_encode(0x5F41), 0xABFBB);
}

#[test]
fn stopped_vector() {
    // derived-other.hex.txt line 20: 0xFFF -> 0xFFF0 / 0x7BDF9 / stopped (0 eRPM).
    let t = DshotTelemetry::from_gcr(0x7BDF9).unwrap();
    assert_eq!(t, DshotTelemetry::Stopped);
    assert_eq!(t.erpm(), Some(0.0));
    assert_eq!(t.emit().unwrap().word(), 0xFFF0);
}

#[test]
fn edt_vectors_never_give_rpm() {
    // derived-other.hex.txt line 21: temperature 35 C = 0x223C, voltage 16.75 V = 0x443C,
    // current 12 A = 0x60C5.
    let t = DshotTelemetry::parse(&TelemetryWord::new_checked(0x223C).unwrap()).unwrap();
    assert_eq!(t, DshotTelemetry::Temperature { celsius: 35 });
    assert_eq!(t.temperature_c(), Some(35.0));
    let v = DshotTelemetry::parse(&TelemetryWord::new_checked(0x443C).unwrap()).unwrap();
    assert_eq!(v.voltage_v(), Some(16.75));
    let c = DshotTelemetry::parse(&TelemetryWord::new_checked(0x60C5).unwrap()).unwrap();
    assert_eq!(c, DshotTelemetry::Current { amps: 12 });
    for t in [t, v, c] {
        assert_eq!(t.erpm(), None, "{t:?}");
        assert!(t.emit().unwrap().is_edt());
    }
    // §5: AM32 announces EDT with 0xE00 (state 0) and 0xEFF.
    let on = DshotTelemetry::parse(&TelemetryWord::from_value(0xE00)).unwrap();
    assert_eq!(on, DshotTelemetry::State(0));
    let d = DshotTelemetry::parse(&TelemetryWord::from_value(0xA12)).unwrap();
    assert_eq!(d, DshotTelemetry::Debug2(0x12));
}

#[test]
fn all_4096_values_round_trip() {
    for value in 0u16..4096 {
        let w = TelemetryWord::from_value(value);
        // receiver rule (§5): XOR of all four nibbles is 0xF
        let x = (w.word() >> 12) ^ (w.word() >> 8) ^ (w.word() >> 4) ^ w.word();
        assert_eq!(x & 0xF, 0xF);
        assert_eq!(TelemetryWord::from_gcr(w.gcr()), Ok(w));
        // every single-bit error in the 16-bit word is caught by the check nibble
        for bit in 0..16 {
            assert!(TelemetryWord::new_checked(w.word() ^ (1 << bit)).is_err());
        }
        // edge runs -> GCR
        let gcr = w.gcr();
        let mut runs = Vec::new();
        let mut last = 0;
        for cell in 1..=20u32 {
            if gcr >> (20 - cell) & 1 == 1 {
                runs.push((cell - last) as u8);
                last = cell;
            }
        }
        assert_eq!(gcr_from_run_lengths(&runs), Ok(gcr));
        match DshotTelemetry::parse(&w) {
            Ok(t) => {
                // parse -> emit gives the word back: every non-EDT value with E >= 1 has the
                // mantissa's top bit set (else it would be EDT), i.e. is in normalised form.
                assert_eq!(t.emit(), Ok(w), "value {value:#05x}");
                assert_eq!(t.erpm().is_none(), w.is_edt());
            }
            Err(e) => {
                assert_eq!(e, WireError::BadField);
                assert_eq!(
                    value & 0x1FF,
                    0,
                    "only a zero mantissa is invalid: {value:#05x}"
                );
            }
        }
    }
}

#[test]
fn frozen_value_is_flagged_at_zero_throttle() {
    // am32-firmware/AM32#406: 0xB51 keeps coming with the motor stopped.
    let w = TelemetryWord::from_value(0xB51);
    let mut d = FrozenDetector::new(5);
    let flags: Vec<bool> = (0..6).map(|_| d.update(&w, true)).collect();
    assert_eq!(flags, [false, false, false, false, true, true]);
    // EDT frames in between do not reset it, a throttle command does.
    assert!(!d.update(&TelemetryWord::from_value(0x223), true));
    assert!(d.update(&w, true));
    assert!(!d.update(&w, false));
    assert!(!d.update(&w, true));
    // the stopped value is never stale
    let stop = TelemetryWord::from_value(0xFFF);
    assert!((0..10).all(|_| !d.update(&stop, true)));
}

#[test]
fn decoder_keeps_edt_out_of_the_rpm_path() {
    // The §5 vectors interleaved as AM32 sends them: eRPM, temperature, eRPM, voltage, current,
    // stopped, plus one corrupted word (0xB511: bad check nibble) and one zero period.
    let mut d = DshotDecoder::new(1, MotorConfig::default());
    let words = [0xB510u16, 0x223C, 0x5F41, 0x443C, 0x60C5, 0xFFF0, 0xB511];
    let samples: Vec<_> = words
        .iter()
        .enumerate()
        .filter_map(|(i, &w)| d.push_word(w, Some(i as f64 * 1e-3)))
        .collect();
    assert_eq!(samples.len(), 6);
    assert!(
        samples
            .iter()
            .all(|s| s.source == Protocol::Dshot && s.channel == 1)
    );
    let rpm: Vec<Option<f64>> = samples.iter().map(|s| s.rpm.map(f64::round)).collect();
    assert_eq!(
        rpm,
        [Some(795.0), None, Some(4286.0), None, None, Some(0.0)]
    );
    assert_eq!(samples[1].temperature_c, Some(35.0));
    assert_eq!(samples[3].voltage_v, Some(16.75));
    assert_eq!(samples[4].current_a, Some(12.0));
    assert_eq!(samples[2].time_s, Some(0.002));
    assert_eq!(d.push_gcr(TelemetryWord::from_value(0).gcr(), None), None);
    assert_eq!(d.push_gcr(0, None), None);
    let s = d.stats();
    assert_eq!(
        (
            s.bytes_in,
            s.frames_accepted,
            s.checksum_errors,
            s.frames_rejected
        ),
        (9, 6, 2, 1)
    );
}

#[test]
fn edge_times_with_jitter_decode() {
    // GCR 0x5D779 (value 0xB51, §5) sent at DShot600 telemetry rate: 5/4 x 600 kbit/s =
    // 750 kbit/s, one cell = 1.333 us. Edges at every 1 bit, with +-20 % of a cell of jitter.
    let cell = 1.0 / 750_000.0;
    let gcr = 0x5D779u32;
    let jitter = [
        0.2, -0.15, 0.1, -0.2, 0.05, 0.18, -0.1, 0.0, 0.12, -0.05, 0.2, -0.2, 0.1,
    ];
    let mut edges = vec![10e-6];
    for cell_i in 1..=20u32 {
        if gcr >> (20 - cell_i) & 1 == 1 {
            let j = jitter[edges.len() % jitter.len()];
            edges.push(10e-6 + (f64::from(cell_i) + j) * cell);
        }
    }
    assert_eq!(gcr_from_edge_times(&edges, cell), Ok(gcr));
    let t = DshotTelemetry::from_gcr(gcr_from_edge_times(&edges, cell).unwrap()).unwrap();
    assert_eq!(t, DshotTelemetry::Erpm { period_us: 10_784 });
    // a cell length 30 % off breaks the rounding: the frame no longer decodes to the same word
    let off = gcr_from_edge_times(&edges, cell * 1.3);
    assert_ne!(off, Ok(gcr));
    assert_eq!(gcr_from_edge_times(&[], cell), Err(WireError::BadField));
    assert_eq!(
        gcr_from_edge_times(&[1.0, 0.5], cell),
        Err(WireError::BadField)
    );
    assert_eq!(
        gcr_from_edge_times(&edges, f64::NAN),
        Err(WireError::BadField)
    );
}
