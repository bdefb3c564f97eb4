//! The protocol factory: one line per protocol, each building the firmware-core decoder
//! (`XxxDecoder::new(channel, motor)`, a [`SampleSource`]).

use firmware_core::sample::{MotorConfig, Protocol};
use firmware_core::stream::{SampleSource, fdr, kiss, vector, vesc};

use super::DecodeError;

/// A boxed decoder that can move between threads.
pub type BoxedSource = Box<dyn SampleSource + Send>;

fn not_yet(protocol: Protocol) -> Result<BoxedSource, DecodeError> {
    Err(DecodeError::NotAvailable {
        protocol: protocol.name(),
        reason: "its decoder is not available yet in this build",
    })
}

/// The decoder for `protocol`, reporting on `channel`, converting eRPM with `motor`.
pub fn decoder_for(
    protocol: Protocol,
    channel: u8,
    motor: MotorConfig,
) -> Result<BoxedSource, DecodeError> {
    match protocol {
        Protocol::Kiss => Ok(Box::new(kiss::KissDecoder::new(channel, motor))),
        Protocol::HobbywingV4 => not_yet(protocol),
        Protocol::HobbywingV3 => not_yet(protocol),
        Protocol::XRotor => not_yet(protocol),
        Protocol::HobbywingV5 => not_yet(protocol),
        Protocol::Vesc => Ok(Box::new(vesc::VescDecoder::new(channel, motor))),
        Protocol::Vector => Ok(Box::new(vector::VectorDecoder::new(channel, motor))),
        Protocol::Nmea => not_yet(protocol),
        Protocol::Fdr => Ok(Box::new(fdr::FdrDecoder::new(channel, motor))),
        Protocol::Dshot => Err(DecodeError::NotAvailable {
            protocol: protocol.name(),
            reason: "DShot telemetry is edge timing on the DShot wire, not a byte capture",
        }),
    }
}

/// The protocols `decode` accepts on the command line (every byte-stream protocol).
pub const BYTE_PROTOCOLS: [Protocol; 9] = [
    Protocol::Kiss,
    Protocol::HobbywingV4,
    Protocol::HobbywingV3,
    Protocol::XRotor,
    Protocol::HobbywingV5,
    Protocol::Vesc,
    Protocol::Vector,
    Protocol::Nmea,
    Protocol::Fdr,
];
