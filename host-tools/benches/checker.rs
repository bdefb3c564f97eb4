//! Per-sample cost of the on-the-fly [`Checker`] (issue 7 target: < 1 µs per sample) and the
//! fixed-size table memory (target: < 16 KiB), measured against a baseline loop that only
//! reads the same samples, in the same run.
//!
//! ```text
//! cargo bench -p host-tools --bench checker
//! ```
//! Samples: a deterministic thesis-like stream built in memory on the timing of the
//! `replay::synth` profile (thesis Table 6.39 steps: two motors every 32 ms with a small RPM
//! wobble, GPS speed at about 5 Hz), replayed `REPEAT` times through
//! (a) the baseline: read each sample's fields and sum them;
//! (b) the firmware loop: `Checker::on_sample`, `DragEstimator::update` + `point_at` +
//!     `Checker::on_drag` for every sample;
//! (c) the host runner `CheckRunner::on_sample_with_drag`, what `wigbench ingest` runs per
//!     live sample (the firmware loop plus the transition bookkeeping).
//!
//! Each figure is the best of `REPEAT` passes (the least disturbed by the other jobs on the
//! machine), in ns per sample.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use firmware_core::calibration::Calibration;
use firmware_core::checks::{Checker, PredictionTable, StabilityTable};
use firmware_core::drag::{DragConfig, DragEstimator};
use firmware_core::sample::{Protocol, Sample};
use wigbench::checks::{BuiltTables, CheckRunner, build_tables};
use wigbench::vehicle::Vehicle;

const REPEAT: usize = 20;

/// A deterministic thesis-like stream: two motors at 32 ms, GPS at 5 Hz (the synth timing).
fn samples() -> Vec<Sample> {
    let csv = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../testdata/thesis/free_running_telemetry.csv"),
    )
    .expect("thesis table");
    let steps = wigbench::replay::synth::parse_steps(&csv).expect("steps");
    let config = wigbench::replay::synth::SynthConfig::default();
    let profile = wigbench::replay::synth::Profile::new(steps, &config);
    let mut out = Vec::new();
    let mut t = 0.0;
    let mut k = 0u64;
    while t < profile.duration_s() {
        let (rpm, kn) = profile.at(t);
        for ch in 0..2u8 {
            let mut s = Sample::new(Protocol::Kiss, ch);
            s.time_s = Some(t + 0.001 * f64::from(ch));
            s.rpm = Some(rpm + (k % 7) as f64);
            s.temperature_c = Some(40.0);
            s.voltage_v = Some(16.4);
            out.push(s);
        }
        if k % 6 == 0 {
            let mut s = Sample::new(Protocol::Nmea, 0);
            s.time_s = Some(t + 0.002);
            s.speed_mps = Some(firmware_core::units::knots_to_mps(kn));
            out.push(s);
        }
        k += 1;
        t += 0.032;
    }
    out
}

/// Best time of `REPEAT` passes of `pass` over `n` samples, ns per sample.
fn best_ns(n: usize, mut pass: impl FnMut()) -> f64 {
    (0..REPEAT)
        .map(|_| {
            let t0 = Instant::now();
            pass();
            t0.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let v = Vehicle::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../logs/thesis-model/vehicle.toml"),
    )
    .expect("thesis vehicle");
    let built = build_tables(&v, &[0, 1]).expect("tables");
    let samples = samples();
    let n = samples.len();

    // (a) Baseline: only read the samples.
    let base = best_ns(n, || {
        let mut acc = 0.0;
        for s in &samples {
            let s = black_box(s);
            acc += s.time_s.unwrap_or(0.0) + s.rpm.unwrap_or(0.0) + s.speed_mps.unwrap_or(0.0);
        }
        black_box(acc);
    });

    // (b) The firmware loop.
    let mut cfg = DragConfig::sequential(2, 0.98, 0.5).expect("config");
    cfg.channels = built.config.channels;
    let with = best_ns(n, || {
        let mut checker = Checker::new(
            built.config,
            built.prediction.clone(),
            built.stability.clone(),
        );
        let mut drag = DragEstimator::new(cfg, Calibration::thesis_line());
        let mut flags = 0u32;
        for s in &samples {
            let s = black_box(s);
            let mut f = checker.on_sample(s);
            drag.update(s);
            if let Some(p) = s.time_s.and_then(|t| drag.point_at(t)) {
                f = checker.on_drag(&p, 0.0);
            }
            flags ^= f.0;
        }
        black_box(flags);
    });

    // (c) The host runner of `wigbench ingest`.
    let mut transitions = 0;
    let host = best_ns(n, || {
        let mut r = CheckRunner::new(&built, 0.98).with_estimator(Calibration::thesis_line(), 0.5);
        for s in &samples {
            black_box(r.on_sample_with_drag(black_box(s)));
        }
        transitions = r.transitions().len();
    });

    println!("checker bench: {n} samples, best of {REPEAT} passes");
    println!("baseline (read only):          {base:8.2} ns/sample");
    println!("checker + drag estimate:       {with:8.2} ns/sample");
    println!(
        "checker cost (minus baseline): {:8.2} ns/sample (target < 1000)",
        with - base
    );
    println!(
        "ratio checker/baseline:        {:8.1}x",
        with / base.max(1e-9)
    );
    println!(
        "host CheckRunner (ingest):     {host:8.2} ns/sample ({transitions} transitions per pass)"
    );
    println!(
        "table memory: PredictionTable {} B, StabilityTable {} B, whole Checker {} B (target < 16384 B)",
        core::mem::size_of::<PredictionTable>(),
        core::mem::size_of::<StabilityTable>(),
        BuiltTables::memory_bytes()
    );
}
