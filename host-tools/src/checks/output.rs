//! Outputs of the checks: the `/checks` MCAP message ([`CheckMessage`], JSON schema
//! [`CHECKS_SCHEMA`]) and the checks CSV ([`ChecksCsv`]).
//!
//! One message / CSV line per [`Transition`]. CSV columns:
//! `time_s,active,raised,cleared,reason`; the flag lists are the stable flag names
//! (`firmware_core::checks::Flags::NAMES`) joined by `|` (empty when none); `reason` lists
//! the Savitsky reasons of `speed_out_of_range` (see [`super::tables`]).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::ChecksError;
use super::runner::Transition;
use crate::recording::JsonSchema;

/// `/checks` message: one flag transition.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct CheckMessage {
    /// Time, s.
    pub time_s: f64,
    /// Flags active after the transition.
    pub active: Vec<String>,
    /// Flags raised.
    pub raised: Vec<String>,
    /// Flags cleared.
    pub cleared: Vec<String>,
    /// Why the speed is out of the Savitsky range (empty unless `speed_out_of_range`).
    pub reason: Vec<String>,
}

fn names(f: firmware_core::checks::Flags) -> Vec<String> {
    f.names().map(str::to_owned).collect()
}

impl From<&Transition> for CheckMessage {
    fn from(t: &Transition) -> Self {
        CheckMessage {
            time_s: t.time_s,
            active: names(t.active),
            raised: names(t.raised),
            cleared: names(t.cleared),
            reason: t.reason_names().into_iter().map(str::to_owned).collect(),
        }
    }
}

/// Schema of [`CheckMessage`].
pub const CHECKS_SCHEMA: JsonSchema = JsonSchema {
    name: "wigbench.Checks",
    text: r#"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "wigbench.Checks",
  "description": "A transition of the on-the-fly check flags: active flags after it, flags raised and cleared, and the Savitsky reasons of speed_out_of_range.",
  "type": "object",
  "properties": {
    "time_s": {"type": "number"},
    "active": {"type": "array", "items": {"type": "string"}},
    "raised": {"type": "array", "items": {"type": "string"}},
    "cleared": {"type": "array", "items": {"type": "string"}},
    "reason": {"type": "array", "items": {"type": "string"}}
  },
  "required": ["time_s", "active", "raised", "cleared", "reason"]
}"#,
};

/// CSV header of the checks file.
pub const CSV_HEADER: &str = "time_s,active,raised,cleared,reason";

/// One CSV line (no newline).
pub fn csv_line(t: &Transition) -> String {
    let m = CheckMessage::from(t);
    format!(
        "{},{},{},{},{}",
        t.time_s,
        m.active.join("|"),
        m.raised.join("|"),
        m.cleared.join("|"),
        m.reason.join("|")
    )
}

/// The checks CSV writer.
pub struct ChecksCsv {
    path: PathBuf,
    out: BufWriter<File>,
}

impl ChecksCsv {
    /// Create the file and write the header.
    pub fn create(path: &Path) -> Result<ChecksCsv, ChecksError> {
        let err = |error| ChecksError::Output {
            path: path.to_owned(),
            error,
        };
        let mut out = BufWriter::new(File::create(path).map_err(err)?);
        writeln!(out, "{CSV_HEADER}").map_err(err)?;
        Ok(ChecksCsv {
            path: path.to_owned(),
            out,
        })
    }

    /// Write one transition.
    pub fn write(&mut self, t: &Transition) -> Result<(), ChecksError> {
        writeln!(self.out, "{}", csv_line(t)).map_err(|error| ChecksError::Output {
            path: self.path.clone(),
            error,
        })
    }

    /// Flush.
    pub fn finish(mut self) -> Result<(), ChecksError> {
        self.out.flush().map_err(|error| ChecksError::Output {
            path: self.path.clone(),
            error,
        })
    }
}
