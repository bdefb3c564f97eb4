//! Decoding a shipped capture into samples for the firmware-style example and the benchmark
//! (the host stand-in for the ESC UART): every input decoded with its detected protocol and
//! merged on time (stable for equal times).

use std::path::Path;

use firmware_core::sample::{MotorConfig, Sample};

use crate::decode::{DecodeError, decoder_for, detect_protocol, feed_chunk};
use crate::input::{self, Chunk, InputError};

/// Errors decoding a capture.
#[derive(Debug, thiserror::Error)]
pub enum SamplesError {
    /// Protocol detection or decoder.
    #[error(transparent)]
    Decode(#[from] DecodeError),
    /// Reading the file.
    #[error(transparent)]
    Input(#[from] InputError),
}

/// Decode every `(channel, path)` and merge the timed samples on time. Samples without a
/// time are dropped (the checks need times).
pub fn decode_merged(
    inputs: &[(u8, &Path)],
    motor: MotorConfig,
) -> Result<Vec<Sample>, SamplesError> {
    let mut all = Vec::new();
    for &(channel, path) in inputs {
        let (protocol, format) = detect_protocol(path, None)?;
        let mut dec = decoder_for(protocol, channel, motor)?;
        let (mut src, _) = input::open(path, Some(format))?;
        let mut chunk = Chunk::default();
        let mut emit = |s: Sample| {
            if s.time_s.is_some_and(f64::is_finite) {
                all.push(s);
            }
        };
        loop {
            chunk.clear();
            let more = src.read_chunk(&mut chunk)?;
            feed_chunk(dec.as_mut(), &chunk, &mut emit);
            if !more {
                dec.flush(&mut emit);
                break;
            }
        }
    }
    all.sort_by(|a, b| a.time_s.unwrap_or(0.0).total_cmp(&b.time_s.unwrap_or(0.0)));
    Ok(all)
}
