//! Unit tests of the KISS resync rules (one test per rule, named after it). Frames are the
//! real BLHeli_32 frames of `testdata/vectors/esc/kiss-blheli32.hex.txt` lines 5–10.

use std::vec::Vec;

use super::*;
use crate::wire::kiss::info::InfoRepr;

const F: [[u8; 10]; 6] = [
    [0x21, 0x04, 0xFC, 0x00, 0x04, 0x00, 0x1A, 0x00, 0x00, 0xB0],
    [0x21, 0x04, 0xDF, 0x00, 0x04, 0x00, 0x1A, 0x00, 0x00, 0x77],
    [0x21, 0x04, 0xD9, 0x00, 0x0E, 0x00, 0x1A, 0x01, 0x42, 0xBA],
    [0x21, 0x04, 0xDA, 0x00, 0x0E, 0x00, 0x1A, 0x01, 0x31, 0x82],
    [0x21, 0x05, 0x04, 0x00, 0x04, 0x00, 0x1A, 0x00, 0x00, 0xF4],
    [0x21, 0x04, 0xFB, 0x00, 0x04, 0x00, 0x1A, 0x00, 0x00, 0xA3],
];

fn volts(f: &Framed<KissFrame>) -> Option<u16> {
    match f.frame {
        KissFrame::Telemetry(r) => Some(r.voltage_raw),
        KissFrame::Info(_) => None,
    }
}

/// Push every byte (optionally timed), then flush until empty; returns frames and stats.
fn run(bytes: &[u8], times: Option<&[f64]>) -> (Vec<Framed<KissFrame>>, FramerStats) {
    let mut k = KissFramer::new();
    let mut out = Vec::new();
    for (i, &b) in bytes.iter().enumerate() {
        if let Some(f) = k.push(b, times.map(|t| t[i])) {
            out.push(f);
        }
    }
    while let Some(f) = k.flush() {
        out.push(f);
    }
    (out, k.stats())
}

fn cat(parts: &[&[u8]]) -> Vec<u8> {
    parts.iter().flat_map(|p| p.iter().copied()).collect()
}

#[test]
fn r1_hunting_needs_a_confirming_second_frame() {
    // Junk, then two frames: the first is accepted only once the second confirms it.
    let bytes = cat(&[&[0x55, 0x13, 0x00], &F[0], &F[1]]);
    let mut k = KissFramer::new();
    let mut got = Vec::new();
    for (i, &b) in bytes.iter().enumerate() {
        if let Some(f) = k.push(b, None) {
            got.push((i, f.offset));
        }
    }
    // F[0] (offset 3) is released at the last byte of F[1] (index 22), F[1] one byte later
    // (here: by flush, the input ended).
    assert_eq!(got, [(22, 3)]);
    assert_eq!(k.flush().map(|f| f.offset), Some(13));
    assert_eq!(k.stats().bytes_skipped, 3);
    assert_eq!(k.stats().frames_rejected, 0);

    // A lone candidate followed by non-frame bytes is rejected (not confirmed).
    let lone = cat(&[&F[2], &[0x5Au8; 10]]);
    let (frames, st) = run(&lone, None);
    assert!(frames.is_empty());
    assert_eq!(st.frames_rejected, 1);
    assert_eq!(st.bytes_skipped, 20);
}

#[test]
fn r1b_period_memory_recovers_between_two_corrupt_frames() {
    // F2 and F4 corrupted: F3 has no confirming successor, but it sits one period after the
    // lost boundary, so it is accepted.
    let (mut b2, mut b4) = (F[2], F[4]);
    b2[1] ^= 0x01;
    b4[8] ^= 0x80;
    let bytes = cat(&[&F[0], &F[1], &b2, &F[3], &b4, &F[5]]);
    let (frames, st) = run(&bytes, None);
    assert_eq!(
        frames.iter().map(|f| f.offset).collect::<Vec<_>>(),
        [0, 10, 30, 50]
    );
    assert_eq!(st.checksum_errors, 2);
    assert_eq!(st.frames_rejected, 0);
    assert_eq!(st.bytes_skipped, 20);
    // Out of phase (one byte dropped before F3: the DShot truncation of §2 "Pitfalls"), R1b
    // does not apply: F3 needs its confirmation by F5.
    let bytes = cat(&[&F[0], &F[1], &F[2][..9], &F[3], &F[5]]);
    let (frames, _) = run(&bytes, None);
    assert_eq!(
        frames.iter().map(|f| f.offset).collect::<Vec<_>>(),
        [0, 10, 29, 39]
    );
}

#[test]
fn r2_locked_frames_come_out_at_their_last_byte() {
    let bytes = cat(&[&F[0], &F[1], &F[2], &F[3]]);
    let mut k = KissFramer::new();
    let mut at = Vec::new();
    for (i, &b) in bytes.iter().enumerate() {
        if let Some(f) = k.push(b, None) {
            at.push((i, f.offset));
        }
    }
    // Confirmation releases F0 at byte 19 and F1 at byte 20; then F2 at 29, F3 at 39.
    assert_eq!(at, [(19, 0), (20, 10), (29, 20), (39, 30)]);
    assert!(k.is_locked());
    assert_eq!(k.stats().frames_accepted, 4);
}

#[test]
fn r3_info_frames_at_a_locked_boundary() {
    let v2 = InfoRepr::KissV2 {
        serial: *b"ESC-SERIAL01",
        firmware_version: 121,
        sub_version: b'b',
        esc_type: 2,
        rotation_reversed: false,
        mode_3d: true,
        reserved: [0, 0],
    };
    let mut info = [0u8; 21];
    v2.emit(&mut info).unwrap();
    let am = InfoRepr::Am32 { eeprom: [0x33; 48] };
    let mut am_bytes = [0u8; 49];
    am.emit(&mut am_bytes).unwrap();

    let bytes = cat(&[&F[0], &F[1], &info, &F[2], &am_bytes, &F[3], &F[4]]);
    let (frames, st) = run(&bytes, None);
    let kinds: Vec<_> = frames
        .iter()
        .map(|f| (f.offset, f.frame.wire_len()))
        .collect();
    assert_eq!(
        kinds,
        [
            (0, 10),
            (10, 10),
            (20, 21),
            (41, 10),
            (51, 49),
            (100, 10),
            (110, 10)
        ]
    );
    assert_eq!(frames[2].frame, KissFrame::Info(v2));
    assert_eq!(frames[4].frame, KissFrame::Info(am));
    assert_eq!(st.checksum_errors, 0);
    assert_eq!(st.bytes_skipped, 0);

    // KISS v1 (15 bytes, byte 12 = firmware version) between telemetry frames.
    let v1 = InfoRepr::KissV1 {
        serial: *b"V1-SERIAL-01",
        firmware_version: 102,
        sub_version: 3,
        esc_type: 1,
    };
    let mut v1b = [0u8; 15];
    v1.emit(&mut v1b).unwrap();
    let (frames, st) = run(&cat(&[&F[0], &F[1], &v1b, &F[2], &F[3]]), None);
    assert_eq!(
        frames.iter().map(|f| f.offset).collect::<Vec<_>>(),
        [0, 10, 20, 35, 45]
    );
    assert_eq!(frames[2].frame, KissFrame::Info(v1));
    assert_eq!(st.checksum_errors, 0);

    // An info frame ending exactly at the end of input is accepted (R6 confirmation).
    let (frames, _) = run(&cat(&[&F[0], &F[1], &info]), None);
    assert_eq!(frames.len(), 3);
    assert_eq!(frames[2].frame, KissFrame::Info(v2));

    // Not while hunting: an info frame at the very start is skipped.
    let (frames, st) = run(&cat(&[&info, &F[0], &F[1]]), None);
    assert_eq!(
        frames.iter().map(|f| f.offset).collect::<Vec<_>>(),
        [21, 31]
    );
    assert_eq!(st.bytes_skipped, 21);
}

#[test]
fn r3_telemetry_takes_precedence_over_an_info_crc_match() {
    // Found by the noise property test: after a locked boundary, 9 noise bytes + 4 frames are
    // exactly 49 bytes whose CRC-8 happens to match, i.e. an "AM32 info frame" ending at end
    // of input. The confirmed telemetry pair inside it wins.
    let r = crate::wire::kiss::TelemetryRepr {
        voltage_raw: 300,
        ..Default::default()
    };
    let mut f = [0u8; 10];
    r.emit(&mut f).unwrap();
    let noise = [185u8, 56, 70, 241, 95, 177, 224, 141, 88];
    let bytes = cat(&[&f, &f, &noise, &f, &f, &f, &f]);
    // The premise: bytes 20..69 do carry a valid 49-byte CRC.
    assert_eq!(crate::checksum::crc8_07(&bytes[20..68]), bytes[68]);
    let (frames, st) = run(&bytes, None);
    assert_eq!(
        frames.iter().map(|f| f.offset).collect::<Vec<_>>(),
        [0, 10, 29, 39, 49, 59]
    );
    assert!(
        frames
            .iter()
            .all(|f| matches!(f.frame, KissFrame::Telemetry(_)))
    );
    assert_eq!(st.bytes_skipped, 9);
}

#[test]
fn r4_corrupt_frame_in_lock_is_a_checksum_error_and_costs_nothing_else() {
    let mut bad = F[2];
    bad[4] ^= 0x10; // bit error in the current field
    let bytes = cat(&[&F[0], &F[1], &bad, &F[3], &F[4], &F[5]]);
    let (frames, st) = run(&bytes, None);
    assert_eq!(
        frames.iter().map(|f| f.offset).collect::<Vec<_>>(),
        [0, 10, 30, 40, 50]
    );
    assert_eq!(st.checksum_errors, 1);
    assert_eq!(st.bytes_skipped, 10);
    assert_eq!(
        frames[2].frame,
        KissFrame::Telemetry(crate::wire::kiss::TelemetryRepr {
            temperature_raw: 0x21,
            voltage_raw: 1242,
            current_raw: 14,
            consumption_mah: 26,
            erpm_div100: 305,
        })
    );

    // Implausible content with a good CRC counts as rejected: 200 V.
    let hv = crate::wire::kiss::TelemetryRepr {
        voltage_raw: 20_000,
        ..Default::default()
    };
    let mut hvb = [0u8; 10];
    hv.emit(&mut hvb).unwrap();
    let (frames, st) = run(&cat(&[&F[0], &F[1], &hvb, &F[3], &F[4]]), None);
    assert_eq!(frames.len(), 4);
    assert_eq!(st.frames_rejected, 1);
    assert_eq!(st.checksum_errors, 0);
}

#[test]
fn r5_idle_gap_locks_and_drops_partial_frames() {
    // One frame alone after a 2 ms gap is accepted at its last byte without confirmation;
    // three stray bytes before the gap are dropped. Byte time 86.8 µs (115200 8N1).
    let bytes = cat(&[&[0x01, 0x02, 0x03], &F[2]]);
    let byte_s = 10.0 / 115_200.0;
    let times: Vec<f64> = (0..bytes.len())
        .map(|i| i as f64 * byte_s + if i >= 3 { 0.002 } else { 0.0 })
        .collect();
    let mut k = KissFramer::new();
    let mut got = Vec::new();
    for (i, &b) in bytes.iter().enumerate() {
        if let Some(f) = k.push(b, Some(times[i])) {
            got.push((i, f.offset, f.time_s));
        }
    }
    assert_eq!(got, [(12, 3, Some(times[3]))]);
    assert_eq!(k.stats().bytes_skipped, 3);

    // Without the gap the same bytes give nothing until flush (no confirmation).
    let (frames, st) = run(&bytes, None);
    assert_eq!(frames.len(), 1); // R6: ends exactly at end of input
    assert_eq!(st.bytes_skipped, 3);
}

#[test]
fn r6_flush_resolves_the_tail() {
    // A candidate ending exactly at end of input is accepted; a partial frame is skipped.
    let (frames, st) = run(&cat(&[&F[0]]), None);
    assert_eq!(frames.len(), 1);
    assert_eq!(st.bytes_skipped, 0);
    let (frames, st) = run(&cat(&[&F[0], &F[1], &F[2][..7]]), None);
    assert_eq!(frames.len(), 2);
    assert_eq!(st.bytes_skipped, 7);
    // After flush the framer hunts again.
    let mut k = KissFramer::new();
    for &b in F[0].iter().chain(F[1].iter()) {
        k.push(b, None);
    }
    while k.flush().is_some() {}
    assert!(!k.is_locked());
}

#[test]
fn feed_fast_path_equals_push() {
    let mut bad = F[3];
    bad[0] ^= 0x04;
    let mut bytes = Vec::new();
    for i in 0..40 {
        bytes.extend_from_slice(if i == 17 { &bad } else { &F[i % 6] });
    }
    let (pushed, st_push) = run(&bytes, None);
    let mut k = KissFramer::new();
    let mut fed = Vec::new();
    k.feed(&bytes, |f| fed.push(f));
    while let Some(f) = k.flush() {
        fed.push(f);
    }
    assert_eq!(fed, pushed);
    assert_eq!(k.stats(), st_push);
    assert_eq!(pushed.len(), 39);
    assert_eq!(volts(&pushed[2]), Some(1241));
}
