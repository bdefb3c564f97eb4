//! End-to-end tests of `wigbench aero` (run the real binary on shipped data).
//!
//! Reference values: docs/reference/equations.md §3 (converged flat plate AR 1.25, α 4°:
//! C_L 0.1228, C_Di 0.00384) and testdata/thesis/vlm_validation_rectangular_wing.csv.

use std::process::Command;

fn wigbench(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wigbench"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(args)
        .output()
        .expect("run wigbench")
}

#[test]
fn plain_planform_json_matches_the_flat_plate_reference() {
    let out = wigbench(&[
        "aero",
        "--aspect-ratio",
        "1.25",
        "--chord",
        "1",
        "--taper",
        "1",
        "--camber",
        "0000",
        "--grid",
        "8x16",
        "--spacing",
        "cosine",
        "--alpha",
        "4",
        "--h-over-c",
        "inf,0.1",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 2);
    let oge = &rows[0];
    assert!(oge["h_over_c"].is_null());
    assert_eq!(oge["alpha_deg"], 4.0);
    assert_eq!(oge["unknowns"], 128);
    let cl = oge["cl"].as_f64().unwrap();
    assert!((cl / 0.1228 - 1.0).abs() < 0.006, "{cl}");
    let (cdi, cdt) = (
        oge["cdi"].as_f64().unwrap(),
        oge["cdi_trefftz"].as_f64().unwrap(),
    );
    assert!((cdi / 0.00384 - 1.0).abs() < 0.01 && (cdi / cdt - 1.0).abs() < 0.01);
    assert!(oge["cd"].as_f64().unwrap() > cdi && oge["cm"].is_f64());
    // In ground effect at h/c 0.1 lift rises (here by 70 %).
    assert_eq!(rows[1]["h_over_c"], 0.1);
    assert!(rows[1]["cl"].as_f64().unwrap() > 1.5 * cl);
}

#[test]
fn vehicle_file_sweep_prints_a_table_and_writes_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("aero.csv");
    let out = wigbench(&[
        "aero",
        "--vehicle",
        "logs/thesis-model/vehicle.toml",
        "--alpha",
        "0:4:4",
        "--h-over-c",
        "0.1,inf",
        "--grid",
        "4x12",
        "--method",
        "thesis",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("alpha_deg") && text.contains("L/D"), "{text}");
    let written = std::fs::read_to_string(&csv).unwrap();
    let header = written.lines().next().unwrap();
    assert!(
        header.starts_with("alpha_deg,h_over_c,cl,cdi,cdi_trefftz"),
        "{header}"
    );
    assert_eq!(written.lines().count(), 5);
    assert!(written.contains(",thesis"));
}

#[test]
fn validate_prints_the_error_table_next_to_the_thesis() {
    let out = wigbench(&["aero", "validate", "--grid", "4x8"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("relative RMS error"), "{text}");
    let line = text
        .lines()
        .find(|l| l.starts_with("jung2008 CL no endplate"))
        .unwrap();
    // The thesis VLM's error, as the thesis reports it: 16 % (equations.md §3).
    assert!(line.trim_end().ends_with("16.4 %"), "{line}");
    // 60 points of each coefficient from Jung et al.
    assert!(
        text.lines()
            .any(|l| l.starts_with("jung2008 CL all") && l.contains(" 60 "))
    );
}

#[test]
fn bad_input_is_a_clear_error() {
    for (args, needle) in [
        (
            vec!["aero", "--aspect-ratio", "1", "--grid", "3x5"],
            "grid '3x5'",
        ),
        (
            vec!["aero", "--aspect-ratio", "1", "--h-over-c=-1"],
            "must be positive",
        ),
        (
            vec!["aero", "--aspect-ratio", "1", "--camber", "64a9"],
            "naca '64a9'",
        ),
        (
            vec!["aero", "--aspect-ratio", "1", "--alpha", "0:x:1"],
            "--alpha",
        ),
        (
            vec!["aero", "--vehicle", "no/such/file.toml"],
            "no/such/file.toml",
        ),
    ] {
        let out = wigbench(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
