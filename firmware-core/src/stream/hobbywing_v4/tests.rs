//! Unit tests of the V4 resync rules; frames from
//! `testdata/vectors/esc/hobbywing-platinum-v4.hex.txt` lines 5, 6 and 10.

use std::vec::Vec;

use super::*;
use crate::stream::{Framer, FramerStats};

const INFO: [u8; 13] = [
    0x9B, 0x9B, 0x03, 0xE8, 0x01, 0x08, 0x5B, 0x00, 0x01, 0x00, 0x21, 0x21, 0xB9,
];
const IDLE: [u8; 20] = [
    0x9B, 0x00, 0x03, 0x31, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x05, 0x4C, 0x00, 0x00, 0x0C,
    0xB4, 0x00, 0x00, 0xB9,
];
const RUN: [u8; 19] = [
    0x9B, 0x00, 0x03, 0xDA, 0x03, 0xE8, 0x02, 0xE8, 0x00, 0xE9, 0x35, 0x05, 0x47, 0x00, 0x00, 0x0C,
    0xA8, 0x0C, 0xA8,
];

fn run(bytes: &[u8]) -> (Vec<Framed<V4Frame>>, FramerStats) {
    let mut k = HobbywingV4Framer::new();
    let mut out: Vec<_> = bytes.iter().filter_map(|&b| k.push(b, None)).collect();
    while let Some(f) = k.flush() {
        out.push(f);
    }
    (out, k.stats())
}

#[test]
fn v4_r1_r2_sync_and_info_frame() {
    let bytes = [&[0x00, 0x42][..], &INFO, &RUN].concat();
    let (frames, st) = run(&bytes);
    assert_eq!(frames.len(), 2);
    assert_eq!(frames[0].offset, 2);
    assert_eq!(frames[0].frame, V4Frame::Info(InfoRepr::V4_LV_SIGNATURE));
    assert_eq!(st.bytes_skipped, 2);
}

#[test]
fn v4_r3_trailer_belongs_to_the_frame_and_implausible_is_rejected() {
    let bytes = [&IDLE[..], &RUN].concat();
    let (frames, st) = run(&bytes);
    assert_eq!(frames.iter().map(|f| f.offset).collect::<Vec<_>>(), [0, 20]);
    assert!(matches!(frames[0].frame, V4Frame::Data(d) if d.idle_trailer));
    assert_eq!(st.bytes_skipped, 0);
    let mut bad = RUN;
    bad[11] = 0x15; // voltage ADC high byte >= 0x10: not 12-bit
    let (frames, st) = run(&[&RUN[..], &bad, &RUN].concat());
    assert_eq!(frames.iter().map(|f| f.offset).collect::<Vec<_>>(), [0, 38]);
    assert_eq!(st.frames_rejected, 1);
}

#[test]
fn v4_r4_needs_the_next_sync() {
    let (frames, st) = run(&[&RUN[..], &[0x00], &RUN].concat());
    assert_eq!(frames.iter().map(|f| f.offset).collect::<Vec<_>>(), [20]);
    assert_eq!(st.frames_rejected, 1);
}

#[test]
fn v4_r5_gap_ends_the_burst() {
    // A frame cut after 10 bytes, 30 ms of silence, a whole frame.
    let bytes = [&RUN[..10], &RUN].concat();
    let mut k = HobbywingV4Framer::new();
    let mut got = Vec::new();
    for (i, &b) in bytes.iter().enumerate() {
        let t = i as f64 * 0.00052 + if i >= 10 { 0.030 } else { 0.0 };
        got.extend(k.push(b, Some(t)).map(|f| f.offset));
    }
    got.extend(k.flush().map(|f| f.offset));
    assert_eq!(got, [10]);
    assert_eq!(k.stats().bytes_skipped, 10);
}

#[test]
fn decoder_without_info_frame_gives_no_voltage() {
    let mut d = HobbywingV4Decoder::new(0, MotorConfig::default());
    let mut out = Vec::new();
    crate::stream::SampleSource::feed(&mut d, &RUN, &mut |s| out.push(s));
    crate::stream::SampleSource::flush(&mut d, &mut |s| out.push(s));
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].voltage_v, None);
    assert_eq!(out[0].throttle, None);
    assert_eq!(out[0].erpm, Some(59_701.0));
    // With the documented default (V4 LV signature), §3.1 line 320: 11.88 V.
    let mut d =
        HobbywingV4Decoder::new(0, MotorConfig::default()).with_scaling(InfoRepr::V4_LV_SIGNATURE);
    let mut out = Vec::new();
    crate::stream::SampleSource::feed(&mut d, &RUN, &mut |s| out.push(s));
    crate::stream::SampleSource::flush(&mut d, &mut |s| out.push(s));
    assert!((out[0].voltage_v.unwrap() - 11.88).abs() < 0.005);
}

#[test]
fn v4_r2_info_shaped_data_frame_is_data() {
    // Counter 0x9B0000, throttle 0x0100, V-ADC 0x02B9: bytes 1, 4, 12 = 9B, 01, B9.
    let d = DataRepr {
        counter: 0x9B_0000,
        throttle: 0x100,
        voltage_adc: 0x2B9,
        ..Default::default()
    };
    let mut b = [0u8; 19];
    d.emit(&mut b).unwrap();
    assert_eq!((b[1], b[4], b[12]), (0x9B, 0x01, 0xB9));
    let (frames, st) = run(&[&b[..], &RUN].concat());
    assert_eq!(frames.len(), 2);
    assert_eq!(frames[0].frame, V4Frame::Data(d));
    assert_eq!(st.frames_rejected, 0);
}
