//! calib.toml: round trips into the core's Calibration, the thesis line bit-exact, and the
//! errors of bad files (each names the file and the key).

use std::path::{Path, PathBuf};

use calib::file::{CalibFile, Provenance};
use calib::fixed::parse_law;
use calib::units::ForceUnit;
use calib::{FitOptions, ModelKind, ReadOptions, fit_rig, read_rig_file};
use firmware_core::calibration::Calibration;

fn rig() -> calib::RigData {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../testdata/thesis/calibration_rig_rpm_thrust.csv");
    read_rig_file(&p, &ReadOptions::default()).unwrap()
}

#[test]
fn every_fitted_model_round_trips_exactly() {
    let d = rig();
    let dir = tempfile::tempdir().unwrap();
    for m in ModelKind::ALL {
        let f = fit_rig(&d, m, &FitOptions::default()).unwrap();
        let path = dir.path().join(format!("{}.toml", m.name()));
        CalibFile::from_fit(
            &f,
            Provenance::now(Some("rig.csv".into()), Some(d.meta.sha256.clone())),
        )
        .save(&path)
        .unwrap();
        let loaded = CalibFile::load(&path).unwrap();
        assert_eq!(loaded, f.calibration(), "{}", m.name());
        // And the loaded calibration gives the fit's own prediction interval at 6979 RPM
        // (the top telemetry RPM of thesis Table 6.39).
        let t = loaded.thrust(6979.0).unwrap();
        let p = f.predict(6979.0);
        assert!((t.pi_half_width_n.unwrap() - p.pi_half_n).abs() <= 1e-12 * p.pi_half_n);
    }
}

#[test]
fn thesis_line_file_equals_the_core_thesis_line() {
    // equations.md §1: T = 0.0003·RPM − 0.334 kgf over the rig range 2085..9900 RPM.
    let d = rig();
    let (lo, hi) = d.rpm_range();
    let law = parse_law("0.0003*rpm - 0.334", ForceUnit::Kgf).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("thesis.toml");
    CalibFile::from_fixed(&law, lo, hi, Provenance::now(None, None))
        .save(&path)
        .unwrap();
    assert_eq!(CalibFile::load(&path).unwrap(), Calibration::thesis_line());
}

fn bad(text: &str) -> String {
    CalibFile::parse(Path::new("cal.toml"), text)
        .and_then(|f| f.to_calibration(Path::new("cal.toml")))
        .unwrap_err()
        .to_string()
}

const GOOD: &str = r#"
[calibration]
model = "linear"
terms = ["1", "rpm"]
coefficients = [-3.9, 0.003]
speed_unit = "rev/min"
thrust_unit = "N"
rpm_min = 2085.0
rpm_max = 9900.0
[calibration.uncertainty]
covariance = [[0.08, -1.3e-5], [-1.3e-5, 2.5e-9]]
residual_variance_n2 = 0.239
t_quantile = 2.16
dof = 13
n = 15
[provenance]
created = "2026-12-12T12:00:00Z"
tool = "test"
"#;

#[test]
fn bad_files_name_the_key() {
    assert!(
        CalibFile::parse(Path::new("cal.toml"), GOOD)
            .unwrap()
            .to_calibration(Path::new("cal.toml"))
            .is_ok()
    );
    let e = bad(&GOOD.replace("thrust_unit = \"N\"", "thrust_unit = \"kgf\""));
    assert!(
        e.starts_with("cal.toml: calibration.thrust_unit must be \"N\""),
        "{e}"
    );
    let e = bad(&GOOD.replace("[[0.08, -1.3e-5], [-1.3e-5, 2.5e-9]]", "[[0.08]]"));
    assert!(
        e.contains("calibration.uncertainty.covariance must be 2×2"),
        "{e}"
    );
    let e = bad(&GOOD.replace("model = \"linear\"", "model = \"cubic-spline\""));
    assert!(
        e.contains("calibration.model: unknown model `cubic-spline`"),
        "{e}"
    );
    let e = bad(&GOOD.replace("terms = [\"1\", \"rpm\"]", "terms = [\"1\", \"rpm^2\"]"));
    assert!(e.contains("do not match model `linear`"), "{e}");
    let e = bad(&GOOD.replace("coefficients = [-3.9, 0.003]", "coefficients = [-3.9]"));
    assert!(
        e.contains("calibration.coefficients has 1 values but the model has 2 terms"),
        "{e}"
    );
    let e = bad(&GOOD.replace("rpm_max = 9900.0", "rpm_max = 1000.0"));
    assert!(e.contains("calibration.rpm_min/rpm_max"), "{e}");
    let e = bad("[calibration]\nmodel = 3\n");
    assert!(e.starts_with("cal.toml: not a calibration file:"), "{e}");
    let e = CalibFile::load(Path::new("/nonexistent/cal.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("/nonexistent/cal.toml: cannot read"), "{e}");
}
