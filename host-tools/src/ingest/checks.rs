//! The on-the-fly checks of a live session ([`crate::checks`], issue 7): the
//! [`CheckRunner`] fed every calibrated sample of the session, its transitions written to MCAP
//! `/checks` (schema [`CHECKS_SCHEMA`], as `wigbench replay` writes them) and, streamed, to a
//! checks CSV (the replay's format, [`crate::checks::output`]).
//!
//! Where it runs: on the sink side of the session (the thread that records and decodes), never
//! in the port reader threads, so a check can never delay a read. Per sample:
//! [`CheckRunner::on_sample_with_drag`] (ESC checks, and the drag checks on the hold-last drag
//! estimate once every motor has a fresh RPM); per received chunk: the framer counters of an
//! ESC input ([`CheckRunner::on_stats`], checksum failure rate; GPS inputs are not checked).
//!
//! Data first: the sink records a sample before the checks see it, and a failing checks CSV
//! (disk full, ...) only stops the checks CSV, never the recording: the error is kept and
//! returned by [`LiveChecks::finish`]. Units: s, as the session clock.

use std::path::Path;

use firmware_core::sample::Sample;
use firmware_core::stream::FramerStats;

use super::record::RecordError;
use crate::checks::{CHECKS_SCHEMA, CheckMessage, CheckRunner, ChecksCsv, ChecksError, Transition};
use crate::recording::{ChannelId, Recorder};

/// The checks of one live session.
pub struct LiveChecks {
    runner: CheckRunner,
    channels: Vec<Option<u8>>,
    csv: Option<ChecksCsv>,
    csv_error: Option<ChecksError>,
    topic: Option<ChannelId>,
    written: u64,
}

impl LiveChecks {
    /// Checks by `runner`; `channels[i]` is the motor channel of session input `i` (`None` for
    /// a GPS: its counters are not checked); `csv`: also write the transitions there.
    pub fn new(
        runner: CheckRunner,
        channels: Vec<Option<u8>>,
        csv: Option<&Path>,
    ) -> Result<LiveChecks, ChecksError> {
        Ok(LiveChecks {
            runner,
            channels,
            csv: csv.map(ChecksCsv::create).transpose()?,
            csv_error: None,
            topic: None,
            written: 0,
        })
    }

    /// The runner (active flags, transitions so far).
    pub fn runner(&self) -> &CheckRunner {
        &self.runner
    }

    /// The active flags for the live view: `ok` or the flag names.
    pub fn status(&self) -> String {
        let v: Vec<&str> = self.runner.active().names().collect();
        if v.is_empty() {
            "ok".to_owned()
        } else {
            v.join(", ")
        }
    }

    fn emit<W: std::io::Write + std::io::Seek>(
        &mut self,
        t: Option<Transition>,
        rec: Option<&mut Recorder<W>>,
    ) -> Result<(), RecordError> {
        let Some(t) = t else { return Ok(()) };
        if let Some(rec) = rec {
            let id = match self.topic {
                Some(id) => id,
                None => *self.topic.insert(rec.channel("/checks", &CHECKS_SCHEMA)?),
            };
            rec.write(id, t.time_s, &CheckMessage::from(&t))?;
        }
        if let Some(csv) = self.csv.as_mut() {
            match csv.write(&t) {
                Ok(()) => self.written += 1,
                Err(e) => {
                    // Stop the checks CSV, keep recording.
                    self.csv_error.get_or_insert(e);
                    self.csv = None;
                }
            }
        }
        Ok(())
    }

    /// One recorded sample (call after recording it).
    pub fn on_sample<W: std::io::Write + std::io::Seek>(
        &mut self,
        s: &Sample,
        rec: Option<&mut Recorder<W>>,
    ) -> Result<(), RecordError> {
        let t = self.runner.on_sample_with_drag(s);
        self.emit(t, rec)
    }

    /// Framer counters of session input `input` at `time_s`.
    pub fn on_stats<W: std::io::Write + std::io::Seek>(
        &mut self,
        input: usize,
        time_s: f64,
        stats: &FramerStats,
        rec: Option<&mut Recorder<W>>,
    ) -> Result<(), RecordError> {
        let Some(&Some(channel)) = self.channels.get(input) else {
            return Ok(());
        };
        let t = self.runner.on_stats(time_s, channel, stats);
        self.emit(t, rec)
    }

    /// Flush the checks CSV (at each session checkpoint).
    pub fn checkpoint(&mut self) {
        if let Some(csv) = self.csv.as_mut() {
            if let Err(e) = csv.flush() {
                self.csv_error.get_or_insert(e);
                self.csv = None;
            }
        }
    }

    /// Transitions written to the checks CSV so far.
    pub fn csv_lines(&self) -> u64 {
        self.written
    }

    /// Finish the checks CSV. Returns the runner and the first checks-CSV error, if any.
    pub fn finish(mut self) -> (CheckRunner, Option<ChecksError>) {
        if let Some(csv) = self.csv.take() {
            if let Err(e) = csv.finish() {
                self.csv_error.get_or_insert(e);
            }
        }
        (self.runner, self.csv_error)
    }
}
