//! Replay throughput: a ~100 MB synthetic capture (two KISS ESC logic-analyser CSVs plus an
//! NMEA GPS CSV when the NMEA emitter is available) replayed to MCAP + samples CSV +
//! segments CSV, against a baseline measured in the same run: reading every input file and
//! copying it to a new file (buffered std::io::copy).
//!
//! Run: `cargo bench -p host-tools --bench replay` (env `WIGBENCH_BENCH_MB` sets the size).
//! Target (issue 9): 100 MB in under 2 s.

use std::path::Path;
use std::time::Instant;

use wigbench::replay::synth::{self, CoreFrames, Profile, SynthConfig};
use wigbench::replay::{self, InputSpec, Outputs, ReplayConfig};

fn size(paths: &[&Path]) -> u64 {
    paths
        .iter()
        .map(|p| std::fs::metadata(p).map(|m| m.len()).unwrap_or(0))
        .sum()
}

fn main() {
    let target_mb: f64 = std::env::var("WIGBENCH_BENCH_MB")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100.0);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let table = std::fs::read_to_string(root.join("testdata/thesis/free_running_telemetry.csv"))
        .expect("thesis table");
    let steps = synth::parse_steps(&table).expect("steps");
    let config = SynthConfig::default();
    // One cycle over the 17 steps writes about 1.45 MB per ESC and 1.2 MB of GPS at the
    // default rates; repeat the steps until the capture reaches the target size.
    let cycle_s = Profile::new(steps.clone(), &config).duration_s();
    let bytes_per_s = 2.0 * 10.0 / config.esc_period_s * 20.0 + 5.0 * 125.0 * 20.0;
    let cycles = ((target_mb * 1e6 / bytes_per_s) / cycle_s).ceil().max(1.0) as usize;
    let long: Vec<_> = std::iter::repeat_n(steps, cycles).flatten().collect();

    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let t0 = Instant::now();
    let gps = match synth::generate(long.clone(), &config, &CoreFrames, d) {
        Ok(_) => true,
        Err(e) => {
            eprintln!("note: {e}; benchmarking the two ESC streams only");
            let profile = Profile::new(long, &config);
            for ch in 0..2 {
                let mut f = std::io::BufWriter::new(
                    std::fs::File::create(d.join(synth::FILES[ch])).expect("create"),
                );
                synth::write_esc(&profile, &config, ch, &CoreFrames, &mut f).expect("write");
                std::io::Write::flush(&mut f).expect("flush");
            }
            false
        }
    };
    let files: Vec<_> = synth::FILES[..if gps { 3 } else { 2 }]
        .iter()
        .map(|f| d.join(f))
        .collect();
    let paths: Vec<&Path> = files.iter().map(|p| p.as_path()).collect();
    let total = size(&paths);
    let mb = total as f64 / 1e6;
    println!(
        "capture: {mb:.1} MB in {} files ({cycles} cycles of the thesis steps), generated in {:.1} s",
        files.len(),
        t0.elapsed().as_secs_f64()
    );

    // Baseline: read + copy every file.
    let t = Instant::now();
    for (i, p) in paths.iter().enumerate() {
        let mut r = std::io::BufReader::with_capacity(1 << 16, std::fs::File::open(p).unwrap());
        let mut w = std::io::BufWriter::with_capacity(
            1 << 16,
            std::fs::File::create(d.join(format!("copy{i}"))).unwrap(),
        );
        std::io::copy(&mut r, &mut w).unwrap();
        std::io::Write::flush(&mut w).unwrap();
    }
    let base_s = t.elapsed().as_secs_f64();

    let mut inputs = vec![
        InputSpec::parse(&format!("kiss:0={}", files[0].display()), 0).unwrap(),
        InputSpec::parse(&format!("kiss:1={}", files[1].display()), 1).unwrap(),
    ];
    if gps {
        inputs.push(InputSpec::parse(&format!("nmea={}", files[2].display()), 2).unwrap());
    }
    let cfg = ReplayConfig::thesis_defaults(inputs);
    let outputs = Outputs {
        mcap: Some(d.join("run.mcap")),
        csv: Some(d.join("run.csv")),
        segments: Some(d.join("segments.csv")),
    };
    let t = Instant::now();
    let summary = replay::replay(&cfg, &outputs, &mut |_, _| {}).expect("replay");
    let replay_s = t.elapsed().as_secs_f64();
    let out_mb = size(&[
        &d.join("run.mcap"),
        &d.join("run.csv"),
        &d.join("segments.csv"),
    ]) as f64
        / 1e6;

    println!(
        "baseline read+copy: {base_s:.3} s = {:.0} MB/s",
        mb / base_s
    );
    println!(
        "replay to MCAP+CSV: {replay_s:.3} s = {:.0} MB/s ({} samples, {} rows, {} segments, {} MCAP messages, {out_mb:.1} MB written)",
        mb / replay_s,
        summary.samples,
        summary.rows,
        summary.segments.len(),
        summary.mcap_messages
    );
    println!(
        "ratio replay/baseline time: {:.1}x; target for 100 MB: < 2 s -> {}",
        replay_s / base_s,
        if replay_s * 100.0 / mb < 2.0 {
            "met"
        } else {
            "NOT met"
        }
    );
}
