//! The protocol factory: one line per protocol, each building the firmware-core decoder
//! (`XxxDecoder::new(channel, motor)`, a [`SampleSource`]).

use firmware_core::sample::{MotorConfig, Protocol};
use firmware_core::stream::{
    SampleSource, fdr, hobbywing_v3, hobbywing_v4, hobbywing_v5, kiss, nmea, vector, vesc, xrotor,
};

use super::DecodeError;

/// A boxed decoder that can move between threads.
pub type BoxedSource = Box<dyn SampleSource + Send>;

/// The decoder for `protocol`, reporting on `channel`, converting eRPM with `motor`.
pub fn decoder_for(
    protocol: Protocol,
    channel: u8,
    motor: MotorConfig,
) -> Result<BoxedSource, DecodeError> {
    match protocol {
        Protocol::Kiss => Ok(Box::new(kiss::KissDecoder::new(channel, motor))),
        Protocol::HobbywingV4 => Ok(Box::new(hobbywing_v4::HobbywingV4Decoder::new(
            channel, motor,
        ))),
        Protocol::HobbywingV3 => Ok(Box::new(hobbywing_v3::HobbywingV3Decoder::new(
            channel, motor,
        ))),
        Protocol::XRotor => Ok(Box::new(xrotor::XRotorDecoder::new(channel, motor))),
        Protocol::HobbywingV5 => Ok(Box::new(hobbywing_v5::HobbywingV5Decoder::new(
            channel, motor,
        ))),
        Protocol::Vesc => Ok(Box::new(vesc::VescDecoder::new(channel, motor))),
        Protocol::Vector => Ok(Box::new(vector::VectorDecoder::new(channel, motor))),
        Protocol::Nmea => Ok(Box::new(nmea::NmeaDecoder::new(channel, motor))),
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
