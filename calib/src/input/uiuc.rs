//! UIUC propeller data files (UIUC Propeller Data Site layout): whitespace-separated columns
//! under a header line, `RPM CT CP` for static tests, `J CT CP eta` for wind-tunnel runs.
//!
//! A static file becomes rig points through the definition of the thrust coefficient,
//! `T = C_T·ρ·n²·D⁴` with n in rev/s (so the caller must give the propeller diameter D in m and
//! the air density ρ in kg/m³ at which thrust is wanted). A wind-tunnel file is C_T at forward
//! speed, not a static sweep, and is refused with a clear error. Errors name file and line.

use std::path::Path;

use crate::error::CalibError;

/// Which UIUC table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UiucKind {
    /// `RPM CT CP`.
    Static,
    /// `J CT CP eta`.
    WindTunnel,
}

/// Propeller and air for turning C_T into thrust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UiucConditions {
    /// Propeller diameter, m.
    pub diameter_m: f64,
    /// Air density, kg/m³.
    pub rho_kg_m3: f64,
}

/// Recognises a UIUC header line.
pub fn kind_of_header(line: &str) -> Option<UiucKind> {
    let t: Vec<String> = line
        .split_whitespace()
        .map(str::to_ascii_uppercase)
        .collect();
    match t.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["RPM", "CT", "CP"] => Some(UiucKind::Static),
        ["J", "CT", "CP", "ETA"] => Some(UiucKind::WindTunnel),
        _ => None,
    }
}

/// Static rows: (line, RPM, C_T), from the text after the header.
pub(crate) fn static_rows(path: &Path, body: &str) -> Result<Vec<(u64, f64, f64)>, CalibError> {
    let mut out = Vec::new();
    for (i, raw) in body.lines().enumerate().skip(1) {
        let line = i as u64 + 1;
        let cells: Vec<&str> = raw.split_whitespace().collect();
        if cells.is_empty() {
            continue;
        }
        if cells.len() < 3 {
            return Err(CalibError::BadValue {
                path: path.to_path_buf(),
                line,
                column: "RPM CT CP".into(),
                message: format!("expected 3 values, found {}", cells.len()),
            });
        }
        let num = |s: &str, col: &str| -> Result<f64, CalibError> {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| CalibError::NotNumeric {
                    path: path.to_path_buf(),
                    line,
                    column: col.into(),
                    value: s.into(),
                })
        };
        let rpm = num(cells[0], "RPM")?;
        let ct = num(cells[1], "CT")?;
        if rpm < 0.0 {
            return Err(CalibError::BadValue {
                path: path.to_path_buf(),
                line,
                column: "RPM".into(),
                message: format!("negative speed `{}`", cells[0]),
            });
        }
        out.push((line, rpm, ct));
    }
    Ok(out)
}

/// `T = C_T·ρ·n²·D⁴`, n = RPM/60 rev/s.
pub fn thrust_from_ct(ct: f64, rpm: f64, c: &UiucConditions) -> f64 {
    let n = rpm / 60.0;
    ct * c.rho_kg_m3 * n * n * c.diameter_m.powi(4)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_and_thrust() {
        assert_eq!(
            kind_of_header("RPM        CT         CP"),
            Some(UiucKind::Static)
        );
        assert_eq!(
            kind_of_header("  J      CT       CP      eta"),
            Some(UiucKind::WindTunnel)
        );
        assert_eq!(kind_of_header("rpm,thrust_kg"), None);
        // C_T = 0.1, ρ = 1.225, 6000 RPM = 100 rev/s, D = 0.2286 m (9 in):
        // T = 0.1·1.225·1e4·0.2286⁴ = 3.34534... N.
        let c = UiucConditions {
            diameter_m: 0.2286,
            rho_kg_m3: 1.225,
        };
        let t = thrust_from_ct(0.1, 6000.0, &c);
        assert!((t - 0.1 * 1.225 * 1e4 * 0.2286_f64.powi(4)).abs() < 1e-12);
        assert!((t - 3.345_34).abs() < 1e-4);
    }
}
