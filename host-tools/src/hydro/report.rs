//! Output of a Savitsky sweep: one serde record per speed (JSON lines) and a fixed-width table.
//!
//! Every field name carries its unit. `valid` is false when the point is outside Savitsky's
//! range or has no equilibrium; `flags` names why. Numbers that do not exist (no equilibrium)
//! are `null` in JSON and `-` in the table, never invented.

use std::io::Write;

use firmware_core::hydro::{Flag, SpeedResult};
use firmware_core::units::{mps_to_knots, n_to_kgf};
use serde::Serialize;

/// Label of the method in every record: Savitsky 1964 long form, prismatic (unstepped) hull.
pub const FORM: &str = "savitsky1964_prismatic";

/// One speed of a sweep, as printed with `--json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SweepRecord {
    /// Method label ([`FORM`]).
    pub form: &'static str,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Speed, knots.
    pub speed_kn: f64,
    /// Speed coefficient V/sqrt(g·b) (null for invalid input).
    pub cv: Option<f64>,
    /// Inside Savitsky's range, with an equilibrium.
    pub valid: bool,
    /// Flag names (see `firmware_core::hydro::Flag::name`).
    pub flags: Vec<&'static str>,
    /// Running trim, degrees.
    pub trim_deg: Option<f64>,
    /// Mean wetted length-beam ratio.
    pub lambda: Option<f64>,
    /// Wetted keel length, m.
    pub keel_wetted_m: Option<f64>,
    /// Wetted chine length, m.
    pub chine_wetted_m: Option<f64>,
    /// Transom draft, m.
    pub transom_draft_m: Option<f64>,
    /// Mean bottom velocity, m/s.
    pub v1_mps: Option<f64>,
    /// Reynolds number.
    pub reynolds: Option<f64>,
    /// Friction coefficient (without ΔC_f).
    pub cf: Option<f64>,
    /// Friction drag, N.
    pub friction_drag_n: Option<f64>,
    /// Total hydrodynamic drag, N.
    pub drag_n: Option<f64>,
    /// Total hydrodynamic drag, kgf.
    pub drag_kgf: Option<f64>,
    /// Thrust along the thrust line, N.
    pub thrust_n: Option<f64>,
    /// Effective power D·V, W.
    pub effective_power_w: Option<f64>,
    /// Centre of pressure forward of the transom, m.
    pub centre_of_pressure_m: Option<f64>,
    /// Load carried by the water, N.
    pub hull_load_n: Option<f64>,
}

impl From<&SpeedResult> for SweepRecord {
    fn from(r: &SpeedResult) -> SweepRecord {
        let p = r.planing.as_ref();
        SweepRecord {
            form: FORM,
            speed_mps: r.speed_mps,
            speed_kn: mps_to_knots(r.speed_mps),
            cv: Some(r.cv).filter(|c| c.is_finite()),
            valid: r.valid(),
            flags: r.flags.iter().map(Flag::name).collect(),
            trim_deg: p.map(|p| p.trim_deg),
            lambda: p.map(|p| p.lambda),
            keel_wetted_m: p.map(|p| p.keel_wetted_m),
            chine_wetted_m: p.map(|p| p.chine_wetted_m),
            transom_draft_m: p.map(|p| p.transom_draft_m),
            v1_mps: p.map(|p| p.v1_mps),
            reynolds: p.map(|p| p.reynolds),
            cf: p.map(|p| p.cf),
            friction_drag_n: p.map(|p| p.friction_drag_n),
            drag_n: p.map(|p| p.drag_n),
            drag_kgf: p.map(|p| n_to_kgf(p.drag_n)),
            thrust_n: p.map(|p| p.thrust_n),
            effective_power_w: p.map(|p| p.effective_power_w),
            centre_of_pressure_m: p.map(|p| p.centre_of_pressure_m),
            hull_load_n: p.map(|p| p.hull_load_n),
        }
    }
}

/// Short status text: `ok`, or the flags (invalidating ones upper-case first).
pub fn status(r: &SpeedResult) -> String {
    let names: Vec<&str> = r.flags.iter().map(Flag::name).collect();
    match (r.valid(), names.is_empty()) {
        (true, true) => "ok".to_owned(),
        (true, false) => format!("ok ({})", names.join(",")),
        (false, _) if r.planing.is_none() => format!("NO RESULT: {}", names.join(",")),
        (false, _) => format!("OUT OF RANGE: {}", names.join(",")),
    }
}

fn cell(v: Option<f64>, width: usize, prec: usize) -> String {
    match v {
        Some(x) => format!("{x:>width$.prec$}"),
        None => format!("{:>width$}", "-"),
    }
}

/// Write the sweep as JSON lines (one object per speed).
pub fn write_json<W: Write>(results: &[SpeedResult], mut w: W) -> std::io::Result<()> {
    for r in results {
        serde_json::to_writer(&mut w, &SweepRecord::from(r))?;
        writeln!(w)?;
    }
    Ok(())
}

/// Write the sweep as a fixed-width table with a unit in every header.
pub fn write_table<W: Write>(results: &[SpeedResult], mut w: W) -> std::io::Result<()> {
    writeln!(
        w,
        "# Savitsky 1964 long form, prismatic hull ({FORM}); OUT OF RANGE rows are not predictions"
    )?;
    writeln!(
        w,
        "{:>8} {:>9} {:>6} {:>8} {:>6} {:>7} {:>7} {:>8} {:>7} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}  status",
        "speed_kn",
        "speed_mps",
        "cv",
        "trim_deg",
        "lambda",
        "lk_m",
        "lc_m",
        "draft_m",
        "v1_mps",
        "re",
        "cf",
        "df_n",
        "drag_n",
        "drag_kgf",
        "thrust_n",
        "power_w",
    )?;
    for r in results {
        let p = r.planing.as_ref();
        writeln!(
            w,
            "{:>8.2} {:>9.3} {} {} {} {} {} {} {} {} {} {} {} {} {} {}  {}",
            mps_to_knots(r.speed_mps),
            r.speed_mps,
            cell(Some(r.cv).filter(|c| c.is_finite()), 6, 2),
            cell(p.map(|p| p.trim_deg), 8, 3),
            cell(p.map(|p| p.lambda), 6, 3),
            cell(p.map(|p| p.keel_wetted_m), 7, 3),
            cell(p.map(|p| p.chine_wetted_m), 7, 3),
            cell(p.map(|p| p.transom_draft_m), 8, 4),
            cell(p.map(|p| p.v1_mps), 7, 3),
            match p {
                Some(p) => format!("{:>9.3e}", p.reynolds),
                None => format!("{:>9}", "-"),
            },
            cell(p.map(|p| p.cf), 8, 6),
            cell(p.map(|p| p.friction_drag_n), 8, 3),
            cell(p.map(|p| p.drag_n), 8, 3),
            cell(p.map(|p| n_to_kgf(p.drag_n)), 8, 4),
            cell(p.map(|p| p.thrust_n), 8, 3),
            cell(p.map(|p| p.effective_power_w), 9, 2),
            status(r),
        )?;
    }
    Ok(())
}
