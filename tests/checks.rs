//! End-to-end tests of the on-the-fly checks (issue 7) through the real `wigbench replay`
//! binary: the flags go to the checks CSV (`--checks`) and to MCAP `/checks`.

use std::path::{Path, PathBuf};
use std::process::Command;

use firmware_core::checks::TABLE_LEN;
use firmware_core::units::{G0, knots_to_mps};
use firmware_core::wire::kiss::TelemetryRepr;
use firmware_core::wire::nmea::{NmeaDate, NmeaRmc};
use wigbench::checks::build_tables;
use wigbench::replay::synth::{self, CoreFrames, FrameSource, GpsFix, KissFields, SynthConfig};
use wigbench::vehicle::Vehicle;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn wigbench(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_wigbench"))
        .args(args)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "wigbench {args:?} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// KISS frames from the firmware-core emit, NMEA RMC from the firmware-core emit.
struct Frames;

impl FrameSource for Frames {
    fn kiss(&self, f: &KissFields, out: &mut Vec<u8>) -> Result<(), String> {
        CoreFrames.kiss(f, out)
    }
    fn nmea(&self, fix: &GpsFix, out: &mut Vec<u8>) -> Result<(), String> {
        let d = fix.date_ddmmyy;
        let rmc = NmeaRmc {
            talker: *b"GP",
            time_s: Some(fix.utc_s),
            valid: true,
            latitude_deg: Some(fix.lat_deg),
            longitude_deg: Some(fix.lon_deg),
            speed_knots: Some(fix.speed_kn),
            course_deg: Some(fix.course_deg),
            date: Some(NmeaDate {
                day: (d / 10_000) as u8,
                month: (d / 100 % 100) as u8,
                year2: (d % 100) as u8,
            }),
            magvar_deg: None,
            mode: Some(b'A'),
            nav_status: None,
        };
        let mut buf = [0u8; 128];
        let n = rmc.emit(&mut buf).map_err(|e| e.to_string())?;
        out.extend_from_slice(&buf[..n]);
        Ok(())
    }
}

/// One line of the checks CSV.
#[derive(Debug)]
struct Line {
    time_s: f64,
    active: Vec<String>,
    reason: Vec<String>,
}

fn read_checks(path: &Path) -> Vec<Line> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,active,raised,cleared,reason"));
    let list = |s: &str| -> Vec<String> {
        s.split('|')
            .filter(|x| !x.is_empty())
            .map(str::to_owned)
            .collect()
    };
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 5, "{l}");
            Line {
                time_s: f[0].parse().unwrap(),
                active: list(f[1]),
                reason: list(f[4]),
            }
        })
        .collect()
}

/// The line in force at time `t` (the last transition at or before it).
fn at(lines: &[Line], t: f64) -> Option<&Line> {
    lines.iter().take_while(|l| l.time_s <= t).last()
}

fn has(l: Option<&Line>, flag: &str) -> bool {
    l.is_some_and(|l| l.active.iter().any(|a| a == flag))
}

#[test]
fn thesis_run_raises_range_and_band_flags_where_the_thesis_shows_them() {
    let dir = tempfile::tempdir().unwrap();
    let csv =
        std::fs::read_to_string(root().join("testdata/thesis/free_running_telemetry.csv")).unwrap();
    let steps = synth::parse_steps(&csv).unwrap();
    let config = SynthConfig::default();
    synth::generate(steps.clone(), &config, &Frames, dir.path()).unwrap();
    let vehicle = root().join("logs/thesis-model/vehicle.toml");
    let checks = dir.path().join("checks.csv");
    let mcap = dir.path().join("run.mcap");
    let p = |n: &str| dir.path().join(n).display().to_string();
    let stdout = wigbench(&[
        "replay",
        &format!("kiss:0={}", p("esc0.csv")),
        &format!("kiss:1={}", p("esc1.csv")),
        &format!("nmea={}", p("gps.csv")),
        "--vehicle",
        vehicle.to_str().unwrap(),
        "--checks",
        checks.to_str().unwrap(),
        "-o",
        mcap.to_str().unwrap(),
    ]);
    assert!(stdout.contains("checks: "), "{stdout}");
    let lines = read_checks(&checks);

    // Our prediction: the table the replay used (thesis vehicle, [checks] grid).
    let built = build_tables(&Vehicle::load(&vehicle).unwrap(), &[0, 1]).unwrap();
    assert!(built.prediction.len() <= TABLE_LEN);
    // The measured drag of each plateau: testdata/thesis/savitsky_vs_free_running.csv,
    // column experiment_free_running_kg (thesis Table 6.40); it is the thesis line applied to
    // the RPM of free_running_telemetry.csv, i.e. what the replay computes from the synthesised
    // RPM (±0.5 % RPM noise).
    let table =
        std::fs::read_to_string(root().join("testdata/thesis/savitsky_vs_free_running.csv"))
            .unwrap();
    let measured_kgf: Vec<(f64, f64)> = table
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[0], f[3])
        })
        .collect();
    let profile = synth::Profile::new(steps.clone(), &config);
    let (mut out_of_range, mut out_of_band, mut in_band) = (0, 0, 0);
    for (i, step) in steps.iter().enumerate() {
        let (a, b) = profile.plateau(i);
        let tm = 0.5 * (a + b);
        let line = at(&lines, tm);
        let v = knots_to_mps(step.speed_kn);
        // Expected range flag: the prediction has a reason at this speed (0 kn is below the
        // table's first point, 0.5 m/s). GPS noise is 0.03 m/s: skip speeds whose reasons
        // change within ±0.1 m/s.
        let reason = |v: f64| built.prediction.at(v).map(|p| p.invalid_reason);
        let r = reason(v);
        if r != reason(v - 0.1) || r != reason(v + 0.1) {
            continue;
        }
        let expect_range = r != Some(0);
        assert_eq!(
            has(line, "speed_out_of_range"),
            expect_range,
            "{} kn at t = {tm}: {line:?}",
            step.speed_kn
        );
        if expect_range {
            out_of_range += 1;
            assert!(
                !line.unwrap().reason.is_empty(),
                "a reason is given: {line:?}"
            );
            continue;
        }
        // Expected band flag: |D_meas − D_pred| > 2 · 0.15 · D_pred (the thesis line has no
        // fit uncertainty, so the band is the prediction's own, [checks] drag_band_k = 2,
        // prediction_rel_u = 0.15). Skip plateaus within ±15 % of the band edge (RPM noise).
        let (_, kgf) = measured_kgf
            .iter()
            .find(|(kn, _)| *kn == step.speed_kn)
            .copied()
            .unwrap();
        let p = built.prediction.at(v).unwrap();
        let pred = p.hydro_drag_n + p.aero_drag_n;
        let ratio = (kgf * G0 - pred).abs() / (2.0 * 0.15 * pred);
        if (0.85..1.15).contains(&ratio) {
            continue;
        }
        assert_eq!(
            has(line, "drag_out_of_band"),
            ratio > 1.0,
            "{} kn: measured {kgf} kgf, predicted {} kgf, |gap|/band {ratio}: {line:?}",
            step.speed_kn,
            pred / G0
        );
        if ratio > 1.0 {
            out_of_band += 1;
        } else {
            in_band += 1;
        }
    }
    // The run must show both effects, or the test proves nothing.
    assert!(out_of_range >= 1, "no low-speed range flag checked");
    assert!(out_of_band >= 1, "no band deviation checked");
    eprintln!("checked: {out_of_range} out of range, {out_of_band} out of band, {in_band} in band");
    // The same transitions are on MCAP /checks.
    let bytes = std::fs::read(&mcap).unwrap();
    let mut n = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/checks" {
            let j: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            for k in ["time_s", "active", "raised", "cleared", "reason"] {
                assert!(j.get(k).is_some(), "{j}");
            }
            n += 1;
        }
    }
    assert_eq!(n, lines.len(), "one /checks message per CSV line");
}

/// Logic-analyser CSV of KISS frames: `(time_s, erpm/100, temperature °C)` per frame.
fn kiss_capture(path: &Path, frames: &[(f64, u16, u8)]) {
    let mut text = String::from(synth::CSV_HEADER);
    text.push('\n');
    let byte_s = 10.0 / 115_200.0;
    for &(t, erpm, temp) in frames {
        let repr = TelemetryRepr {
            temperature_raw: temp,
            voltage_raw: 1660,
            current_raw: 500,
            consumption_mah: 10,
            erpm_div100: erpm,
        };
        let mut buf = [0u8; 16];
        let n = repr.emit(&mut buf).unwrap();
        for (i, b) in buf[..n].iter().enumerate() {
            text.push_str(&format!("{:.7},0x{b:02X},,\n", t + i as f64 * byte_s));
        }
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn frozen_rpm_and_over_temperature_raise_at_the_right_samples() {
    // Two ESCs, one KISS frame every 32 ms (BLHeli_32 auto-telemetry, telemetry-formats.md §2).
    // ESC 0 repeats one eRPM from frame 0 (the AM32 stale-period fault); ESC 1 runs with a
    // changing RPM and heats by 1 °C per frame from 60 °C.
    let dir = tempfile::tempdir().unwrap();
    let period = 0.032;
    let n = 120;
    let esc0: Vec<(f64, u16, u8)> = (0..n).map(|k| (k as f64 * period, 350, 40)).collect();
    let esc1: Vec<(f64, u16, u8)> = (0..n)
        .map(|k| (0.010 + k as f64 * period, 300 + k as u16, 60 + k as u8))
        .collect();
    kiss_capture(&dir.path().join("esc0.csv"), &esc0);
    kiss_capture(&dir.path().join("esc1.csv"), &esc1);
    let checks = dir.path().join("checks.csv");
    let vehicle = root().join("logs/thesis-model/vehicle.toml");
    let p = |n: &str| dir.path().join(n).display().to_string();
    wigbench(&[
        "replay",
        &format!("kiss:0={}", p("esc0.csv")),
        &format!("kiss:1={}", p("esc1.csv")),
        "--vehicle",
        vehicle.to_str().unwrap(),
        "--checks",
        checks.to_str().unwrap(),
    ]);
    let lines = read_checks(&checks);
    let first = |flag: &str| {
        lines
            .iter()
            .find(|l| l.active.iter().any(|a| a == flag))
            .map(|l| l.time_s)
    };
    // Frozen: [checks] frozen_rpm_s = 2.0 s of an unchanged non-zero RPM; ESC 0's frame k is
    // at k·32 ms, so the first frame with t ≥ 2.0 s is k = 63 (2.016 s). The sample time is the
    // time of the frame's first byte.
    let frozen = first("rpm_frozen").expect("rpm_frozen raised");
    assert!((frozen - 63.0 * period).abs() < 1e-6, "{frozen}");
    // Over temperature: max_temperature_c = 90 °C, reached at ESC 1's frame 30 (60 + 30),
    // at 0.010 + 30·0.032 = 0.970 s.
    let hot = first("over_temperature").expect("over_temperature raised");
    assert!((hot - (0.010 + 30.0 * period)).abs() < 1e-6, "{hot}");
    // Neither before: the line in force just before each time lacks the flag.
    assert!(!has(at(&lines, frozen - 1e-3), "rpm_frozen"));
    assert!(!has(at(&lines, hot - 1e-3), "over_temperature"));
}
