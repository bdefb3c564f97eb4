//! Writes the SYNTHESISED recorded-stream version of the thesis free-running run
//! (Saputra 2011, Table 6.39, `testdata/thesis/free_running_telemetry.csv`) into
//! `logs/thesis-model/` (or the directory given): `esc0.csv`, `esc1.csv` (KISS telemetry)
//! and `gps.csv` (NMEA RMC + VTG), logic-analyser CSV with byte times.
//!
//! Run: `cargo run -p host-tools --example synth_thesis_run [OUT_DIR]`.
//! Parameters: `wigbench::replay::synth::SynthConfig::default()` (listed in logs/README.md).

use std::path::PathBuf;

use wigbench::replay::synth::{self, CoreFrames, SynthConfig};

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("logs/thesis-model"));
    let table = root.join("testdata/thesis/free_running_telemetry.csv");
    let result = std::fs::read_to_string(&table)
        .map_err(|e| format!("{}: {e}", table.display()))
        .and_then(|text| synth::parse_steps(&text))
        .and_then(|steps| synth::generate(steps, &SynthConfig::default(), &CoreFrames, &dir));
    match result {
        Ok(r) => {
            println!("{:#?}", SynthConfig::default());
            println!(
                "wrote {} ({} s): ESC frames {:?}, corrupted {:?}, GPS epochs {}",
                dir.display(),
                r.duration_s,
                r.esc_frames,
                r.esc_corrupted,
                r.gps_epochs
            );
        }
        Err(e) => {
            eprintln!("synth_thesis_run: error: {e}");
            std::process::exit(2);
        }
    }
}
