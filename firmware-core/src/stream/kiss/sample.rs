//! [`KissDecoder`]: KISS framer + motor config → [`Sample`]s (telemetry-formats.md §2).
//!
//! Each telemetry frame gives one sample: eRPM (wire × 100) and mechanical RPM through the
//! channel's [`MotorConfig`] (`Sample::with_erpm`), voltage, current (`None` when saturated at
//! 0xFFFF), temperature (unsigned or AM32-signed, see [`TemperatureEncoding`]) and consumption.
//! KISS telemetry carries no throttle or speed. Info frames emit nothing; the last one is
//! kept ([`KissDecoder::last_info`]).

use super::{KissFrame, KissFramer};
use crate::sample::{MotorConfig, Protocol, Sample};
use crate::stream::{Framed, Framer, FramerStats, SampleSource};
use crate::wire::kiss::TelemetryRepr;
use crate::wire::kiss::info::InfoRepr;

/// How the temperature byte is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TemperatureEncoding {
    /// Unsigned byte, °C (KISS, BLHeli_32). The default.
    #[default]
    Unsigned,
    /// Signed byte, °C (AM32).
    Signed,
}

/// KISS / BLHeli_32 / AM32 sample decoder.
#[derive(Debug, Clone)]
pub struct KissDecoder {
    framer: KissFramer,
    channel: u8,
    motor: MotorConfig,
    temperature: TemperatureEncoding,
    last_info: Option<InfoRepr>,
}

impl KissDecoder {
    /// Decoder for motor `channel` with its pole count and gear ratio.
    pub fn new(channel: u8, motor: MotorConfig) -> KissDecoder {
        KissDecoder {
            framer: KissFramer::new(),
            channel,
            motor,
            temperature: TemperatureEncoding::Unsigned,
            last_info: None,
        }
    }

    /// Read the temperature byte as `encoding` (AM32: [`TemperatureEncoding::Signed`]).
    pub fn with_temperature_encoding(mut self, encoding: TemperatureEncoding) -> KissDecoder {
        self.temperature = encoding;
        self
    }

    /// The last ESC-info frame seen, if any.
    pub fn last_info(&self) -> Option<&InfoRepr> {
        self.last_info.as_ref()
    }

    /// The underlying framer (lock state, info-frame count).
    pub fn framer(&self) -> &KissFramer {
        &self.framer
    }

    /// The sample of one telemetry frame.
    pub fn sample(&self, r: &TelemetryRepr, time_s: Option<f64>) -> Sample {
        self.mapping().sample(r, time_s)
    }

    fn mapping(&self) -> Mapping {
        Mapping {
            channel: self.channel,
            motor: self.motor,
            temperature: self.temperature,
        }
    }
}

#[derive(Clone, Copy)]
struct Mapping {
    channel: u8,
    motor: MotorConfig,
    temperature: TemperatureEncoding,
}

impl Mapping {
    #[inline]
    fn sample(&self, r: &TelemetryRepr, time_s: Option<f64>) -> Sample {
        let mut s = Sample::new(Protocol::Kiss, self.channel).with_erpm(r.erpm(), &self.motor);
        s.time_s = time_s;
        s.voltage_v = r.voltage_v();
        s.current_a = r.current_a();
        s.temperature_c = Some(match self.temperature {
            TemperatureEncoding::Unsigned => r.temperature_c(),
            TemperatureEncoding::Signed => r.temperature_c_signed(),
        });
        s.consumption_mah = Some(r.consumption_mah());
        s
    }

    #[inline]
    fn handle(
        &self,
        f: Framed<KissFrame>,
        last_info: &mut Option<InfoRepr>,
        emit: &mut dyn FnMut(Sample),
    ) {
        match f.frame {
            KissFrame::Telemetry(r) => emit(self.sample(&r, f.time_s)),
            KissFrame::Info(i) => *last_info = Some(i),
        }
    }
}

impl SampleSource for KissDecoder {
    fn push(&mut self, byte: u8, time_s: Option<f64>, emit: &mut dyn FnMut(Sample)) {
        if let Some(f) = self.framer.push(byte, time_s) {
            self.mapping().handle(f, &mut self.last_info, emit);
        }
    }

    fn flush(&mut self, emit: &mut dyn FnMut(Sample)) {
        let m = self.mapping();
        while let Some(f) = self.framer.flush() {
            m.handle(f, &mut self.last_info, emit);
        }
    }

    fn stats(&self) -> FramerStats {
        self.framer.stats()
    }

    fn feed(&mut self, bytes: &[u8], emit: &mut dyn FnMut(Sample)) {
        let m = self.mapping();
        let last_info = &mut self.last_info;
        self.framer.feed(bytes, |f| m.handle(f, last_info, emit));
    }
}
