//! Sample output of `wigbench decode`: CSV (fixed columns, empty where unknown) or JSON lines
//! (one [`SampleMessage`](crate::recording::SampleMessage) per line, `null` where unknown).

use std::io::Write;

use firmware_core::sample::Sample;

use crate::recording::SampleMessage;

/// CSV header of `decode` output, in this order (issue 2).
pub const CSV_HEADER: &str = "time_s,source,channel,erpm,rpm,voltage_v,current_a,temperature_c,consumption_mah,throttle,speed_mps";

/// Output encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// Comma-separated, header line first.
    Csv,
    /// One JSON object per line.
    Jsonl,
}

/// Writes samples in one [`OutputFormat`].
pub struct SampleWriter<W: Write> {
    out: W,
    format: OutputFormat,
    header_done: bool,
    line: Vec<u8>,
    written: u64,
}

fn opt(line: &mut Vec<u8>, v: Option<f64>) {
    line.push(b',');
    if let Some(v) = v {
        // `{}` on f64 prints the shortest text that reads back to the same value.
        let _ = write!(line, "{v}");
    }
}

impl<W: Write> SampleWriter<W> {
    /// Wrap `out`.
    pub fn new(out: W, format: OutputFormat) -> Self {
        SampleWriter {
            out,
            format,
            header_done: false,
            line: Vec::with_capacity(256),
            written: 0,
        }
    }

    /// Write the CSV header now (also done by the first sample).
    pub fn header(&mut self) -> std::io::Result<()> {
        if !self.header_done && self.format == OutputFormat::Csv {
            writeln!(self.out, "{CSV_HEADER}")?;
        }
        self.header_done = true;
        Ok(())
    }

    /// Write one sample.
    pub fn write(&mut self, s: &Sample) -> std::io::Result<()> {
        self.header()?;
        self.line.clear();
        match self.format {
            OutputFormat::Csv => {
                if let Some(t) = s.time_s {
                    let _ = write!(self.line, "{t}");
                }
                let _ = write!(self.line, ",{},{}", s.source.name(), s.channel);
                for v in [
                    s.erpm,
                    s.rpm,
                    s.voltage_v,
                    s.current_a,
                    s.temperature_c,
                    s.consumption_mah,
                    s.throttle,
                    s.speed_mps,
                ] {
                    opt(&mut self.line, v);
                }
            }
            OutputFormat::Jsonl => {
                serde_json::to_writer(&mut self.line, &SampleMessage::from(s))
                    .map_err(std::io::Error::other)?;
            }
        }
        self.line.push(b'\n');
        self.written += 1;
        self.out.write_all(&self.line)
    }

    /// Flush what was written so far to the inner writer.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }

    /// Samples written.
    pub fn count(&self) -> u64 {
        self.written
    }

    /// Flush and return the inner writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.header()?;
        self.out.flush()?;
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use firmware_core::sample::{MotorConfig, Protocol};

    #[test]
    fn csv_and_jsonl_rows() {
        // telemetry-formats.md §2: 21 04 D9 00 0E 00 1A 01 42 BA -> 33 °C, 12.41 V, 0.14 A,
        // 26 mAh, 32 200 eRPM, 4 600 RPM at 14 poles.
        let mut s = Sample::new(Protocol::Kiss, 0).with_erpm(32_200.0, &MotorConfig::default());
        s.temperature_c = Some(33.0);
        s.voltage_v = Some(12.41);
        s.current_a = Some(0.14);
        s.consumption_mah = Some(26.0);
        let mut w = SampleWriter::new(Vec::new(), OutputFormat::Csv);
        w.write(&s).unwrap();
        let text = String::from_utf8(w.finish().unwrap()).unwrap();
        assert_eq!(
            text,
            format!("{CSV_HEADER}\n,kiss,0,32200,4600,12.41,0.14,33,26,,\n")
        );
        let mut w = SampleWriter::new(Vec::new(), OutputFormat::Jsonl);
        s.time_s = Some(0.25);
        w.write(&s).unwrap();
        let text = String::from_utf8(w.finish().unwrap()).unwrap();
        let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
        assert_eq!(v["rpm"], 4600.0);
        assert_eq!(v["time_s"], 0.25);
        assert!(v["speed_mps"].is_null());
    }
}
