//! Recording a rig session: ESC telemetry (decoded samples) and load-cell lines (assembled
//! here from the raw byte stream) paired into `(time, rpm, force)` points.
//!
//! Pairing rule: each load-cell reading takes the newest RPM of the rig's motor channel if it
//! is at most `max_rpm_age_s` old (hold-last); readings without a fresh RPM are counted and
//! not used. Raw bytes of both ports go to the MCAP (when given), with the ESC samples on
//! `/esc/<channel>` and the paired points on `/rig/points`, so the session can be analysed
//! again later.

use std::path::Path;

use firmware_core::sample::Sample;
use firmware_core::stream::{FramerStats, SampleSource};
use serde::Serialize;

use super::loadcell::{FieldSelector, ForceScale, parse_line};
use crate::ingest::port::{PortEvent, byte_times};
use crate::ingest::record::sample_topic;
use crate::ingest::session::IngestSink;
use crate::recording::{JsonSchema, Recorder, RecordingError};

/// Longest load-cell line kept; longer lines are counted as bad and dropped.
pub const MAX_LINE: usize = 256;

/// A decoder for the load-cell port that emits no samples (its lines are handled by the
/// [`RigSink`] from the raw stream); it only counts bytes.
#[derive(Debug, Default)]
pub struct LineInput {
    stats: FramerStats,
}

impl SampleSource for LineInput {
    fn push(&mut self, _byte: u8, _time_s: Option<f64>, _emit: &mut dyn FnMut(Sample)) {
        self.stats.bytes_in += 1;
    }
    fn flush(&mut self, _emit: &mut dyn FnMut(Sample)) {}
    fn stats(&self) -> FramerStats {
        self.stats
    }
}

/// JSON schema of `/rig/points`.
pub const POINT_SCHEMA: JsonSchema = JsonSchema {
    name: "wigbench.RigPoint",
    text: r#"{"type":"object","title":"wigbench.RigPoint","properties":{"time_s":{"type":"number"},"rpm":{"type":"number","description":"mechanical rev/min"},"thrust_n":{"type":"number"}},"required":["time_s","rpm","thrust_n"]}"#,
};

#[derive(Serialize)]
struct PointMessage {
    time_s: f64,
    rpm: f64,
    thrust_n: f64,
}

/// The rig sink (see the module docs).
pub struct RigSink<W: std::io::Write + std::io::Seek> {
    recorder: Option<Recorder<W>>,
    esc_input: usize,
    cell_input: usize,
    channel: u8,
    cell_baud: u32,
    selector: FieldSelector,
    scale: ForceScale,
    max_rpm_age_s: f64,
    line: Vec<u8>,
    line_overflow: bool,
    last_cell_time: f64,
    last_rpm: Option<(f64, f64)>,
    /// Paired points so far.
    pub points: Vec<(f64, f64, f64)>,
    /// Load-cell lines read.
    pub lines: u64,
    /// Lines that held no reading (with the last such error).
    pub bad_lines: u64,
    /// The last bad-line message.
    pub last_bad_line: Option<String>,
    /// Readings dropped because no fresh RPM existed.
    pub unpaired: u64,
}

/// What the rig sink needs to know.
#[derive(Debug, Clone)]
pub struct RigInputs {
    /// Session index of the ESC port.
    pub esc_input: usize,
    /// Session index of the load-cell port.
    pub cell_input: usize,
    /// Telemetry channel of the rig's motor.
    pub channel: u8,
    /// Load-cell port baud (for byte times).
    pub cell_baud: u32,
    /// Which field of a line is the reading.
    pub selector: FieldSelector,
    /// Reading → N.
    pub scale: ForceScale,
    /// Oldest RPM paired with a reading, s.
    pub max_rpm_age_s: f64,
}

impl<W: std::io::Write + std::io::Seek> RigSink<W> {
    /// A sink writing to `recorder` (optional).
    pub fn new(recorder: Option<Recorder<W>>, cfg: RigInputs) -> Self {
        RigSink {
            recorder,
            esc_input: cfg.esc_input,
            cell_input: cfg.cell_input,
            channel: cfg.channel,
            cell_baud: cfg.cell_baud,
            selector: cfg.selector,
            scale: cfg.scale,
            max_rpm_age_s: cfg.max_rpm_age_s,
            line: Vec::with_capacity(MAX_LINE),
            line_overflow: false,
            last_cell_time: 0.0,
            last_rpm: None,
            points: Vec::new(),
            lines: 0,
            bad_lines: 0,
            last_bad_line: None,
            unpaired: 0,
        }
    }

    /// Finish the MCAP (if any).
    pub fn finish(self) -> Result<(Vec<(f64, f64, f64)>, u64), RecordingError> {
        let n = match self.recorder {
            Some(r) => r.finish()?,
            None => 0,
        };
        Ok((self.points, n))
    }

    fn on_line(&mut self, t: f64) -> Result<(), RecordingError> {
        self.lines += 1;
        let text = String::from_utf8_lossy(&self.line).into_owned();
        self.line.clear();
        if std::mem::take(&mut self.line_overflow) {
            self.bad_lines += 1;
            self.last_bad_line = Some(format!(
                "load-cell line {}: longer than {MAX_LINE} bytes",
                self.lines
            ));
            return Ok(());
        }
        if text.trim().is_empty() {
            self.lines -= 1;
            return Ok(());
        }
        let reading = match parse_line(&text, &self.selector, self.lines) {
            Ok(v) => v,
            Err(e) => {
                self.bad_lines += 1;
                self.last_bad_line = Some(e.to_string());
                return Ok(());
            }
        };
        let force = self.scale.force_n(reading);
        match self.last_rpm {
            Some((tr, rpm)) if t >= tr && t - tr <= self.max_rpm_age_s => {
                self.points.push((t, rpm, force));
                if let Some(r) = self.recorder.as_mut() {
                    let ch = r.channel("/rig/points", &POINT_SCHEMA)?;
                    r.write(
                        ch,
                        t,
                        &PointMessage {
                            time_s: t,
                            rpm,
                            thrust_n: force,
                        },
                    )?;
                }
            }
            _ => self.unpaired += 1,
        }
        Ok(())
    }
}

impl<W: std::io::Write + std::io::Seek> IngestSink for RigSink<W> {
    type Error = RecordingError;

    fn raw(
        &mut self,
        input: usize,
        label: &str,
        time_s: f64,
        bytes: &[u8],
    ) -> Result<(), RecordingError> {
        if let Some(r) = self.recorder.as_mut() {
            r.write_raw(label, time_s, bytes)?;
        }
        if input == self.cell_input {
            let times: Vec<f64> =
                byte_times(time_s, bytes.len(), self.cell_baud, self.last_cell_time).collect();
            self.last_cell_time = time_s;
            for (&b, t) in bytes.iter().zip(times) {
                match b {
                    b'\n' | b'\r' => self.on_line(t)?,
                    _ if self.line.len() >= MAX_LINE => self.line_overflow = true,
                    _ => self.line.push(b),
                }
            }
        }
        Ok(())
    }

    fn sample(&mut self, input: usize, s: &Sample) -> Result<(), RecordingError> {
        if input == self.esc_input && s.channel == self.channel {
            if let (Some(t), Some(rpm)) = (s.time_s, s.rpm) {
                self.last_rpm = Some((t, rpm));
            }
        }
        if let Some(r) = self.recorder.as_mut() {
            r.write_sample(&sample_topic(s), s)?;
        }
        Ok(())
    }

    fn port_event(
        &mut self,
        _input: usize,
        _label: &str,
        _ev: &PortEvent,
    ) -> Result<(), RecordingError> {
        // A lost port ends the current partial line: it cannot be completed across the gap.
        self.line.clear();
        Ok(())
    }

    fn checkpoint(&mut self) -> Result<(), RecordingError> {
        if let Some(r) = self.recorder.as_mut() {
            r.flush()?;
        }
        Ok(())
    }
}

/// Air density written into the rig file's metadata: ρ = p/(287.05·T) (equations.md §1).
pub fn air_density_metadata(
    temp_c: Option<f64>,
    pressure_pa: Option<f64>,
) -> Vec<(String, String)> {
    match (temp_c, pressure_pa) {
        (Some(t), Some(p)) => {
            let rho =
                firmware_core::units::air_density(p, t + firmware_core::units::ZERO_CELSIUS_K);
            vec![
                ("air_temperature_c".into(), format!("{t}")),
                ("air_pressure_pa".into(), format!("{p}")),
                ("air_density_kg_m3".into(), format!("{rho:.5}")),
            ]
        }
        _ => Vec::new(),
    }
}

/// Write `rig.csv` (steps, metadata) from the points of a session.
pub fn write_rig_file(
    path: &Path,
    points: &[(f64, f64, f64)],
    cfg: &super::steps::StepConfig,
    mut metadata: Vec<(String, String)>,
) -> std::io::Result<super::steps::RigAnalysis> {
    let a = super::steps::analyse(points, cfg);
    metadata.push(("points".into(), points.len().to_string()));
    metadata.push((
        "step_rules".into(),
        format!(
            "new step when |rpm - mean| > max({} * mean, {} rpm); settle {} s; min {} samples; zero below {} rpm",
            cfg.rpm_rel_tol, cfg.rpm_abs_tol, cfg.settle_s, cfg.min_samples, cfg.zero_rpm
        ),
    ));
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    super::steps::write_rig_csv(&mut f, &a, &metadata)?;
    std::io::Write::flush(&mut f)?;
    Ok(a)
}

#[cfg(test)]
mod tests {
    //! A simulated rig on two pseudo-terminal pairs: the ESC streams KISS telemetry every
    //! 20 ms, the load cell prints raw counts at 10 Hz (`w=<counts>`); the fan follows
    //! T = k·n² with k = 2.4e-8 N/rpm² plus noise; the load cell creeps. The ESC port is
    //! unplugged and replugged once mid-sweep.
    use super::*;
    use crate::ingest::session::{LiveInput, SessionTiming, run_session};
    use crate::rig::loadcell::LoadCellCal;
    use crate::rig::steps::StepConfig;
    use firmware_core::sample::MotorConfig;
    use firmware_core::stream::kiss::KissDecoder;
    use firmware_core::wire::kiss::TelemetryRepr;
    use serialport::{SerialPort, TTYPort};
    use std::io::Write;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    const K: f64 = 2.4e-8;
    const CAL: LoadCellCal = LoadCellCal {
        tare_counts: 8_000.0,
        scale_n_per_count: 1e-4,
    };

    /// Deterministic noise in [-1, 1] (xorshift).
    fn noise(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    #[test]
    fn simulated_rig_steps_fit_and_survive_a_replug() {
        let dir = tempfile::tempdir().unwrap();
        let esc_link = dir.path().join("esc");
        let (esc_master, esc_slave) = TTYPort::pair().unwrap();
        std::os::unix::fs::symlink(esc_slave.name().unwrap(), &esc_link).unwrap();
        let (mut cell_master, cell_slave) = TTYPort::pair().unwrap();
        let cell_path = cell_slave.name().unwrap();

        // Throttle plan: zero, 4 steps up, zero; 2.5 s each.
        let plan = [0.0, 3000.0, 5000.0, 7000.0, 9000.0, 0.0];
        let step_s = 2.5;
        let rpm_at = move |t: f64| plan[((t / step_s) as usize).min(plan.len() - 1)];
        let total = plan.len() as f64 * step_s;
        let stop = Arc::new(AtomicBool::new(false));
        let t0 = Instant::now();

        let esc_stop = stop.clone();
        let link = esc_link.clone();
        let esc = std::thread::spawn(move || {
            let mut master = Some(esc_master);
            let mut slave = Some(esc_slave);
            let mut replugged = false;
            let mut rng = 7u64;
            while t0.elapsed().as_secs_f64() < total {
                let t = t0.elapsed().as_secs_f64();
                if !replugged && t > 6.0 {
                    // Unplug for 0.3 s in the middle of the 5000-rpm step, then replug.
                    drop(master.take());
                    drop(slave.take());
                    std::thread::sleep(Duration::from_millis(300));
                    let (m, s) = TTYPort::pair().unwrap();
                    std::fs::remove_file(&link).unwrap();
                    std::os::unix::fs::symlink(s.name().unwrap(), &link).unwrap();
                    master = Some(m);
                    slave = Some(s);
                    replugged = true;
                    continue;
                }
                let rpm = rpm_at(t) + 10.0 * noise(&mut rng);
                let erpm100 = (rpm.max(0.0) * 7.0 / 100.0).round() as u16;
                let r = TelemetryRepr {
                    temperature_raw: 30,
                    voltage_raw: 1200,
                    current_raw: 500,
                    consumption_mah: 1,
                    erpm_div100: erpm100,
                };
                let mut b = [0u8; 10];
                r.emit(&mut b).unwrap();
                if let Some(m) = master.as_mut() {
                    let _ = m.write_all(&b);
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            esc_stop.store(true, Ordering::Relaxed);
            // Keep the port open until the session has stopped (no second "unplug").
            (master, slave)
        });
        let cell = std::thread::spawn(move || {
            let mut rng = 11u64;
            while t0.elapsed().as_secs_f64() < total {
                let t = t0.elapsed().as_secs_f64();
                let rpm = rpm_at(t);
                let creep_n = 0.02 * t / total;
                let force = K * rpm * rpm + creep_n + 0.003 * noise(&mut rng);
                let counts = CAL.tare_counts + force / CAL.scale_n_per_count;
                let _ = cell_master.write_all(format!("t={t:.2} w={counts:.1}\r\n").as_bytes());
                std::thread::sleep(Duration::from_millis(100));
            }
            cell_master
        });

        // Each ESC frame is decoded with its receive time; 14 poles: rpm = erpm/7.
        let inputs = vec![
            LiveInput {
                label: "esc".into(),
                path: esc_link.to_str().unwrap().to_owned(),
                baud: 115_200,
                decoder: Box::new(KissDecoder::new(0, MotorConfig::default())),
            },
            LiveInput {
                label: "loadcell".into(),
                path: cell_path,
                baud: 9600,
                decoder: Box::new(LineInput::default()),
            },
        ];
        let mut sink: RigSink<std::io::Cursor<Vec<u8>>> = RigSink::new(
            None,
            RigInputs {
                esc_input: 0,
                cell_input: 1,
                channel: 0,
                cell_baud: 9600,
                selector: FieldSelector::parse("w"),
                scale: ForceScale::Counts(CAL),
                max_rpm_age_s: 0.5,
            },
        );
        let timing = SessionTiming {
            duration: Some(Duration::from_secs(60)),
            wait_for_ports: Duration::ZERO,
            status_every: Duration::from_millis(200),
        };
        let (_, status) = run_session(inputs, &mut sink, stop, timing, |_, _, _| {}).unwrap();
        let _esc_pair = esc.join().unwrap();
        let _cell_master = cell.join().unwrap();
        drop(cell_slave);
        assert_eq!(status[0].gaps, 1, "the ESC unplug is recorded as one gap");
        assert_eq!(sink.bad_lines, 0);
        let (points, _) = sink.finish().unwrap();
        let a = crate::rig::steps::analyse(
            &points,
            &StepConfig {
                settle_s: 0.5,
                ..StepConfig::default()
            },
        );
        let rpms: Vec<f64> = a
            .steps
            .iter()
            .map(|s| (s.rpm / 1000.0).round() * 1000.0)
            .collect();
        assert_eq!(rpms, [3000.0, 5000.0, 7000.0, 9000.0], "{a:?}");
        // Step means within 4 standard errors (plus the 0.5 % RPM quantisation of eRPM/100).
        for s in &a.steps {
            let want = K * s.rpm * s.rpm;
            assert!(
                (s.thrust_n - want).abs() < 4.0 * s.thrust_se_n + 0.005,
                "{s:?} want {want}"
            );
        }
        // Creep: 0.02 N over the run, zero steps centred about 12.5 s apart of 15 s.
        let drift = a.zero_drift_n.unwrap();
        assert!((drift - 0.02 * 12.5 / 15.0).abs() < 0.004, "{drift}");
        // Fit T = k·n² to the steps with the calib crate: k within 2 % of the simulated law.
        let rpm: Vec<f64> = a.steps.iter().map(|s| s.rpm).collect();
        let thrust: Vec<f64> = a.steps.iter().map(|s| s.thrust_n).collect();
        let lines: Vec<u64> = (1..=rpm.len() as u64).collect();
        let fit = calib::fit(
            &calib::FitInput {
                path: std::path::Path::new("simulated rig"),
                rpm: &rpm,
                thrust_n: &thrust,
                lines: &lines,
            },
            calib::ModelKind::Square,
            &calib::FitOptions::default(),
        )
        .unwrap();
        let k = fit.coefficients[0];
        assert!((k - K).abs() / K < 0.02, "k = {k}");
    }
}
