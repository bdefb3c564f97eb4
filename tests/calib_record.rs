//! End-to-end test of `wigbench calib record --fit` on a simulated rig (issue 8): two
//! pseudo-terminal pairs, the ESC streaming KISS telemetry every 20 ms and the load cell
//! printing raw counts (`w=<counts>`) at 10 Hz. The fan follows T = k·n² with
//! k = 2.4e-8 N/rpm² plus noise; the load cell creeps by 0.02 N over the run; each port is
//! unplugged and replugged once. Expected: the throttle steps, their mean thrusts within their
//! noise, the creep removed, and the fitted k within 2 % of the simulated law.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use firmware_core::wire::kiss::TelemetryRepr;
use serialport::{SerialPort, TTYPort};

const K: f64 = 2.4e-8;
const TARE: f64 = 8_000.0;
const N_PER_COUNT: f64 = 1e-4;
const PLAN: [f64; 6] = [0.0, 3000.0, 5000.0, 7000.0, 9000.0, 0.0];
const STEP_S: f64 = 2.5;

/// Deterministic noise in [-1, 1] (xorshift).
fn noise(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

fn rpm_at(t: f64) -> f64 {
    PLAN[((t / STEP_S) as usize).min(PLAN.len() - 1)]
}

/// A port behind a symlink that can be unplugged and replugged.
struct Plug {
    link: PathBuf,
    pair: Option<(TTYPort, TTYPort)>,
}

impl Plug {
    fn new(link: &Path) -> Plug {
        let mut p = Plug {
            link: link.to_owned(),
            pair: None,
        };
        p.replug();
        p
    }
    fn replug(&mut self) {
        let (m, s) = TTYPort::pair().unwrap();
        let _ = std::fs::remove_file(&self.link);
        std::os::unix::fs::symlink(s.name().unwrap(), &self.link).unwrap();
        self.pair = Some((m, s));
    }
    fn write(&mut self, b: &[u8]) {
        if let Some((m, _)) = self.pair.as_mut() {
            let _ = m.write_all(b);
        }
    }
}

#[test]
fn record_fit_on_a_simulated_rig_with_replugs() {
    let dir = tempfile::tempdir().unwrap();
    let esc_link = dir.path().join("esc");
    let cell_link = dir.path().join("cell");
    let rig = dir.path().join("rig.csv");
    let calib = dir.path().join("calib.toml");
    let cell_toml = dir.path().join("cell.toml");
    std::fs::write(
        &cell_toml,
        format!("tare_counts = {TARE}\nscale_n_per_count = {N_PER_COUNT}\n"),
    )
    .unwrap();

    // Start the recorder before any pty exists in this process (pty descriptors would be
    // inherited by the child and keep an "unplugged" port alive).
    let mut child = Command::new(env!("CARGO_BIN_EXE_wigbench"))
        .args(["calib", "record", "--esc-port"])
        .arg(&esc_link)
        .args(["--protocol", "kiss", "--poles", "14", "--thrust-port"])
        .arg(&cell_link)
        .args([
            "--thrust-field",
            "w",
            "--thrust-units",
            "counts",
            "--loadcell",
        ])
        .arg(&cell_toml)
        .args([
            "--settle-s",
            "0.5",
            "--wait-for-ports",
            "10s",
            "--status-interval",
            "0.5",
        ])
        .args(["--air-temp-c", "20", "--air-pressure-pa", "101325"])
        .args(["--fit", "--model", "square", "--calib-out"])
        .arg(&calib)
        .arg("-o")
        .arg(&rig)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let total = PLAN.len() as f64 * STEP_S;
    let t0 = Instant::now();
    let done = Arc::new(AtomicBool::new(false));

    let esc_link2 = esc_link.clone();
    let esc = std::thread::spawn(move || {
        let mut plug = Plug::new(&esc_link2);
        std::thread::sleep(Duration::from_millis(300)); // let the recorder open both ports
        let mut replugged = false;
        let mut rng = 7u64;
        while t0.elapsed().as_secs_f64() < total {
            let t = t0.elapsed().as_secs_f64();
            if !replugged && t > 6.0 {
                plug.pair = None; // unplug in the middle of the 5000-rpm step
                std::thread::sleep(Duration::from_millis(300));
                plug.replug();
                replugged = true;
                continue;
            }
            let rpm = rpm_at(t) + 10.0 * noise(&mut rng);
            let r = TelemetryRepr {
                temperature_raw: 30,
                voltage_raw: 1200,
                current_raw: 500,
                consumption_mah: 1,
                erpm_div100: (rpm.max(0.0) * 7.0 / 100.0).round() as u16,
            };
            let mut b = [0u8; 10];
            r.emit(&mut b).unwrap();
            plug.write(&b);
            std::thread::sleep(Duration::from_millis(20));
        }
        plug
    });
    let done2 = done.clone();
    let cell = std::thread::spawn(move || {
        let mut plug = Plug::new(&cell_link);
        let mut replugged = false;
        let mut rng = 11u64;
        while t0.elapsed().as_secs_f64() < total {
            let t = t0.elapsed().as_secs_f64();
            if !replugged && t > 11.0 {
                plug.pair = None; // unplug during the 9000-rpm step
                std::thread::sleep(Duration::from_millis(300));
                plug.replug();
                replugged = true;
                continue;
            }
            let force = K * rpm_at(t).powi(2) + 0.02 * t / total + 0.003 * noise(&mut rng);
            plug.write(format!("t={t:.2} w={:.1}\r\n", TARE + force / N_PER_COUNT).as_bytes());
            std::thread::sleep(Duration::from_millis(100));
        }
        done2.store(true, Ordering::Relaxed);
        plug
    });
    let _esc = esc.join().unwrap();
    let _cell = cell.join().unwrap();
    assert!(done.load(Ordering::Relaxed));
    std::thread::sleep(Duration::from_millis(300));
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let t1 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        assert!(
            t1.elapsed() < Duration::from_secs(20),
            "calib record did not stop on Ctrl-C"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}\n{stderr}");

    let text = std::fs::read_to_string(&rig).unwrap();
    // ρ = 101325 / (287.05 · 293.15) = 1.20412 kg/m³ in the metadata.
    assert!(text.contains("# air_density_kg_m3: 1.20412"), "{text}");
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    let rpm: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    let steps: Vec<f64> = rpm.iter().map(|r| (r / 1000.0).round() * 1000.0).collect();
    assert_eq!(steps, [3000.0, 5000.0, 7000.0, 9000.0], "{text}\n{stdout}");
    for r in &rows {
        let (n, t, se): (f64, f64, f64) = (
            r[0].parse().unwrap(),
            r[1].parse().unwrap(),
            r[3].parse().unwrap(),
        );
        // Mean within 4 standard errors, plus 0.005 N for the eRPM/100 quantisation (0.5 %).
        assert!((t - K * n * n).abs() < 4.0 * se + 0.005, "{r:?}");
    }
    let drift: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("# zero_drift_n: "))
        .unwrap()
        .parse()
        .unwrap();
    // Zero steps centred about 12.5 s apart of the 15 s run: 0.02 · 12.5 / 15 N.
    assert!((drift - 0.02 * 12.5 / 15.0).abs() < 0.004, "{drift}");
    // The fit of T = k·n² written by --fit.
    let cal = calib::CalibFile::read(&calib).unwrap();
    let k = cal.calibration.coefficients[0];
    assert_eq!(cal.calibration.model, "square");
    assert!((k - K).abs() / K < 0.02, "k = {k}\n{}", cal.to_toml());
}
