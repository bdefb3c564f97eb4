//! Outputs of the checks: the `/checks` MCAP message ([`CheckMessage`], JSON schema
//! [`CHECKS_SCHEMA`]) and the checks CSV ([`ChecksCsv`]).
//!
//! One message / CSV line per [`Transition`]. CSV columns:
//! `time_s,active,raised,cleared,reason`; the flag lists are the stable flag names
//! (`firmware_core::checks::Flags::NAMES`) joined by `|` (empty when none); `reason` lists
//! the Savitsky reasons of `speed_out_of_range` (see [`super::tables`]).
//!
//! [`read_checks_csv`] reads such a file back into transitions (`wigbench validate --checks`);
//! a wrong header, field count, time or name is an error naming the file and the line.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::ChecksError;
use super::runner::Transition;
use super::tables::reason_bit;
use crate::recording::JsonSchema;
use firmware_core::checks::Flags;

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

    /// Flush what was written so far (the file stays open).
    pub fn flush(&mut self) -> Result<(), ChecksError> {
        self.out.flush().map_err(|error| ChecksError::Output {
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

/// Read a checks CSV (as [`ChecksCsv`] writes it) back into transitions, in file order.
pub fn read_checks_csv(path: &Path) -> Result<Vec<Transition>, ChecksError> {
    let text = std::fs::read_to_string(path).map_err(|error| ChecksError::Input {
        path: path.to_owned(),
        error,
    })?;
    parse_checks_csv(&text, path)
}

/// Parse the text of a checks CSV; `path` is used in messages.
pub fn parse_checks_csv(text: &str, path: &Path) -> Result<Vec<Transition>, ChecksError> {
    let err = |line: usize, message: String| ChecksError::Parse {
        path: path.to_owned(),
        line,
        message,
    };
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r'));
    match lines.next() {
        Some(h) if h == CSV_HEADER => {}
        h => {
            return Err(err(
                1,
                format!(
                    "header {:?}: expected {CSV_HEADER:?} (a checks CSV of `wigbench replay --checks`)",
                    h.unwrap_or("")
                ),
            ));
        }
    }
    let mut out = Vec::new();
    for (i, l) in lines.enumerate() {
        let n = i + 2;
        if l.is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != 5 {
            return Err(err(
                n,
                format!("{} fields: expected 5 ({CSV_HEADER})", f.len()),
            ));
        }
        let time_s: f64 = f[0]
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| err(n, format!("time_s {:?}: expected a finite number", f[0])))?;
        let flags = |k: usize| -> Result<Flags, ChecksError> {
            let mut acc = Flags::NONE;
            for name in f[k].split('|').filter(|x| !x.is_empty()) {
                let flag = Flags::NAMES
                    .iter()
                    .find(|(_, fname)| *fname == name)
                    .map(|(flag, _)| *flag)
                    .ok_or_else(|| {
                        err(
                            n,
                            format!("unknown flag {name:?}: expected one of the check flag names"),
                        )
                    })?;
                acc = acc.union(flag);
            }
            Ok(acc)
        };
        let mut reason = 0u16;
        for name in f[4].split('|').filter(|x| !x.is_empty()) {
            reason |= reason_bit(name).ok_or_else(|| {
                err(
                    n,
                    format!(
                        "unknown reason {name:?}: expected a Savitsky flag name or outside_table"
                    ),
                )
            })?;
        }
        out.push(Transition {
            time_s,
            active: flags(1)?,
            raised: flags(2)?,
            cleared: flags(3)?,
            reason,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_and_errors_name_the_line() {
        let t = [
            Transition {
                time_s: 0.1 + 0.2,
                active: Flags::SPEED_OUT_OF_RANGE.union(Flags::RPM_FROZEN),
                raised: Flags::SPEED_OUT_OF_RANGE.union(Flags::RPM_FROZEN),
                cleared: Flags::NONE,
                reason: REASON_CV_AND_TABLE,
            },
            Transition {
                time_s: 12.5,
                active: Flags::DRAG_OUT_OF_BAND,
                raised: Flags::DRAG_OUT_OF_BAND,
                cleared: Flags::SPEED_OUT_OF_RANGE.union(Flags::RPM_FROZEN),
                reason: 0,
            },
        ];
        let mut text = format!("{CSV_HEADER}\n");
        for x in &t {
            text.push_str(&csv_line(x));
            text.push('\n');
        }
        assert_eq!(
            text.lines().nth(1),
            Some(
                "0.30000000000000004,speed_out_of_range|rpm_frozen,speed_out_of_range|rpm_frozen,,cv_below_range|outside_table"
            )
        );
        let back = parse_checks_csv(&text, Path::new("c.csv")).unwrap();
        assert_eq!(back, t);
        for (bad, msg) in [
            ("time,active\n", "c.csv: line 1: header"),
            (
                "time_s,active,raised,cleared,reason\n1,,,\n",
                "c.csv: line 2: 4 fields",
            ),
            (
                "time_s,active,raised,cleared,reason\n1,,,,\nx,,,,\n",
                "c.csv: line 3: time_s \"x\"",
            ),
            (
                "time_s,active,raised,cleared,reason\n1,hot,,,\n",
                "c.csv: line 2: unknown flag \"hot\"",
            ),
            (
                "time_s,active,raised,cleared,reason\n1,,,,bogus\n",
                "c.csv: line 2: unknown reason \"bogus\"",
            ),
        ] {
            let e = parse_checks_csv(bad, Path::new("c.csv"))
                .unwrap_err()
                .to_string();
            assert!(e.starts_with(msg), "{e}");
        }
    }

    /// `cv_below_range` (Savitsky flag 0, bit 0) and `outside_table` (bit 15).
    const REASON_CV_AND_TABLE: u16 = 1 | (1 << 15);
}
