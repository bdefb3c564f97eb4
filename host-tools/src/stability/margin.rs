//! `wigbench stability ssm`: centres, static stability margin, the D test, take-off criteria.

use std::fmt::Write as _;

use firmware_core::stability::Derivatives;
use firmware_core::stability::margin::takeoff_criteria;
use serde::Serialize;

use super::{StabilityError, fmt_num};

/// The thesis's take-off criteria (with a hydrodynamic centre).
#[derive(Debug, Clone, Serialize)]
pub struct TakeoffReport {
    /// Hydrodynamic centre in pitch, chords forward of the CG.
    pub x_hp: f64,
    /// (1) SSM > 0.
    pub ssm_positive: bool,
    /// (2) CG upstream of the hydrodynamic centre.
    pub cg_upstream_of_hcp: bool,
    /// (3) Aerodynamic centre in height upstream of the hydrodynamic centre.
    pub ach_upstream_of_hcp: bool,
    /// All three.
    pub all: bool,
}

/// The report.
#[derive(Debug, Clone, Serialize)]
pub struct MarginReport {
    /// Inputs.
    pub cl_alpha: f64,
    /// Inputs.
    pub cm_alpha: f64,
    /// Inputs.
    pub cl_h: f64,
    /// Inputs.
    pub cm_h: f64,
    /// X_α = C_mα/C_Lα, chords forward of the CG.
    pub x_alpha: f64,
    /// X_h = C_mh/C_Lh, chords forward of the CG.
    pub x_h: f64,
    /// X_h − X_α, chords.
    pub ssm: f64,
    /// C_Lh·C_mα − C_Lα·C_mh.
    pub d: f64,
    /// D > 0.
    pub stable: bool,
    /// SSM > 0.
    pub ssm_positive: bool,
    /// The SSM sign and the D sign agree (they do when C_Lα·C_Lh < 0).
    pub conventions_agree: bool,
    /// Centre in pitch, chords aft of the leading edge (with `--cg-x-over-c`).
    pub x_alpha_aft_le: Option<f64>,
    /// Centre in height, chords aft of the leading edge (with `--cg-x-over-c`).
    pub x_h_aft_le: Option<f64>,
    /// Take-off criteria (with `--x-hp`).
    pub takeoff: Option<TakeoffReport>,
}

/// Build the report. `cg_x_over_c`: CG position aft of the leading edge, chords;
/// `x_hp`: hydrodynamic centre in pitch, chords forward of the CG.
pub fn margin_report(
    d: &Derivatives,
    cg_x_over_c: Option<f64>,
    x_hp: Option<f64>,
) -> Result<MarginReport, StabilityError> {
    let m = d
        .static_margin()
        .map_err(|e| StabilityError::Input(e.to_string()))?;
    let takeoff = x_hp.map(|x| {
        let t = takeoff_criteria(&m, x);
        TakeoffReport {
            x_hp: x,
            ssm_positive: t.ssm_positive,
            cg_upstream_of_hcp: t.cg_upstream_of_hcp,
            ach_upstream_of_hcp: t.ach_upstream_of_hcp,
            all: t.all(),
        }
    });
    Ok(MarginReport {
        cl_alpha: d.cl_alpha,
        cm_alpha: d.cm_alpha,
        cl_h: d.cl_h,
        cm_h: d.cm_h,
        x_alpha: m.x_alpha,
        x_h: m.x_h,
        ssm: m.ssm,
        d: m.d,
        stable: m.stable(),
        ssm_positive: m.ssm_positive(),
        conventions_agree: m.conventions_agree(),
        x_alpha_aft_le: cg_x_over_c.map(|x| x - m.x_alpha),
        x_h_aft_le: cg_x_over_c.map(|x| x - m.x_h),
        takeoff,
    })
}

/// The report as text.
pub fn format_margin(r: &MarginReport) -> String {
    let mut o = String::new();
    let yn = |b: bool| if b { "yes" } else { "no" };
    let _ = writeln!(
        o,
        "X_alpha = Cm_alpha/CL_alpha = {} c (forward of CG)",
        fmt_num(r.x_alpha)
    );
    let _ = writeln!(
        o,
        "X_h     = Cm_h/CL_h         = {} c (forward of CG)",
        fmt_num(r.x_h)
    );
    if let (Some(a), Some(h)) = (r.x_alpha_aft_le, r.x_h_aft_le) {
        let _ = writeln!(
            o,
            "aft of the leading edge: X_alpha {} c, X_h {} c",
            fmt_num(a),
            fmt_num(h)
        );
    }
    let _ = writeln!(
        o,
        "SSM = X_h - X_alpha = {} c  (> 0: {})",
        fmt_num(r.ssm),
        yn(r.ssm_positive)
    );
    let _ = writeln!(
        o,
        "D = CL_h*Cm_alpha - CL_alpha*Cm_h = {}  (> 0: {})",
        fmt_num(r.d),
        yn(r.stable)
    );
    if !r.conventions_agree {
        let _ = writeln!(
            o,
            "warning: CL_alpha*CL_h > 0, so the SSM sign is not a verdict; D decides"
        );
    }
    if let Some(t) = &r.takeoff {
        let _ = writeln!(
            o,
            "take-off criteria (hydrodynamic centre {} c forward of CG):",
            fmt_num(t.x_hp)
        );
        let _ = writeln!(o, "  (1) SSM > 0:                 {}", yn(t.ssm_positive));
        let _ = writeln!(
            o,
            "  (2) CG upstream of HCP:      {}",
            yn(t.cg_upstream_of_hcp)
        );
        let _ = writeln!(
            o,
            "  (3) ACh upstream of HCP:     {}",
            yn(t.ach_upstream_of_hcp)
        );
    }
    let _ = writeln!(
        o,
        "verdict: {}",
        if r.stable {
            "statically stable"
        } else {
            "not statically stable"
        }
    );
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// testdata/thesis/ssm_without_endplate.csv (thesis §4.2 SSM table, no endplate):
    /// quantity -> values at h/c 0.06, 0.1, 0.3 (verdict row as text).
    fn thesis() -> (HashMap<String, Vec<f64>>, Vec<String>) {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../testdata/thesis/ssm_without_endplate.csv"
        );
        let mut rd = csv::Reader::from_path(path).unwrap();
        let mut nums = HashMap::new();
        let mut verdicts = Vec::new();
        for rec in rd.records() {
            let rec = rec.unwrap();
            let vals: Vec<&str> = rec.iter().skip(1).collect();
            if &rec[0] == "verdict" {
                verdicts = vals.iter().map(|s| s.to_string()).collect();
            } else {
                nums.insert(
                    rec[0].to_owned(),
                    vals.iter().map(|s| s.parse().unwrap()).collect(),
                );
            }
        }
        (nums, verdicts)
    }

    #[test]
    fn thesis_ssm_table_sign_logic() {
        let (t, verdicts) = thesis();
        assert_eq!(verdicts, ["stable", "not stable", "stable"]);
        for k in 0..3 {
            let d = Derivatives {
                cl_alpha: t["Cla"][k],
                cm_alpha: t["Cma"][k],
                cl_h: t["Clz"][k],
                cm_h: t["Cmz"][k],
            };
            let r = margin_report(&d, Some(0.3), None).unwrap();
            // The thesis's Xa and Xz are positions aft of the leading edge with the moment
            // reference (CG) at 0.3c: Xa = 0.3 − Cmα/CLα, reproduced to its 8 printed digits.
            assert!((r.x_alpha_aft_le.unwrap() - t["Xa"][k]).abs() < 5e-9, "{k}");
            assert!((r.x_h_aft_le.unwrap() - t["Xz"][k]).abs() < 5e-8, "{k}");
            // Its verdicts follow the sign of D (and SSM, since CLα·CLh < 0 here).
            assert_eq!(r.stable, verdicts[k] == "stable", "{k}: D = {}", r.d);
            assert!(r.conventions_agree);
            // Printed SSM = Xa − Xz + XH (XH = CmH/ClH, −0.0001 at h/c 0.06, 0 elsewhere):
            // at h/c 0.06 it is 0.00066083, not X_h − X_α = 0.00076083 (half a unit in the
            // last printed digit: 5e-8 at h/c 0.1, −0.0005636).
            let printed = t["SSM"][k];
            assert!(
                (t["Xa"][k] - t["Xz"][k] + t["XH"][k] - printed).abs() < 5e-8,
                "{k}"
            );
            let gap = (r.ssm - printed).abs();
            if k == 0 {
                assert!((gap - 1.0e-4).abs() < 1e-8, "{gap}");
            } else {
                assert!(gap < 5e-7, "{k}: {gap}");
            }
            // The printed digits do not decide any verdict: with each derivative off by half
            // a unit in its last printed digit, D can take either sign.
            let half = Derivatives {
                cl_alpha: 0.5e-4,
                cm_alpha: if k == 0 { 0.5e-3 } else { 0.5e-4 },
                cl_h: if k == 2 { 0.5e-3 } else { 0.5e-4 },
                cm_h: 0.5e-4,
            };
            let (lo, hi) = d.d_range(&half);
            assert!(lo < 0.0 && hi > 0.0, "{k}: D in [{lo}, {hi}]");
        }
    }

    #[test]
    fn takeoff_report() {
        let d = Derivatives {
            cl_alpha: 1.0,
            cm_alpha: -0.3,
            cl_h: -2.0,
            cm_h: 0.2,
        };
        let r = margin_report(&d, None, Some(-0.2)).unwrap();
        assert!(r.takeoff.as_ref().unwrap().all);
        assert!(format_margin(&r).contains("verdict: statically stable"));
        let bad = Derivatives { cl_alpha: 0.0, ..d };
        assert!(margin_report(&bad, None, None).is_err());
    }
}
