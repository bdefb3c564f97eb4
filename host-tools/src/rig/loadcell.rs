//! Load-cell input: one reading per line, and the tare/scale calibration.
//!
//! Line formats (chosen by [`FieldSelector`]):
//! * a bare number: `1234.5`;
//! * CSV fields: `17,1234.5,22.1` with the thrust field chosen by 0-based index;
//! * `key=value` pairs separated by spaces, commas or semicolons: `t=17 w=1234.5`, chosen by key.
//!
//! Values are either already in a force/mass unit (`--units N|kgf|gf|lbf`) or raw counts of an
//! HX711-style amplifier, made newtons by a [`LoadCellCal`]: `F = (counts − tare) · scale`.
//! A line that does not hold the selected field is an error naming the line number; the
//! recorder counts it and goes on (a load cell sometimes prints a banner at power-up).

use std::path::Path;

use firmware_core::units;
use serde::{Deserialize, Serialize};

/// Which field of a line is the reading.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FieldSelector {
    /// The whole line is one number.
    Bare,
    /// 0-based CSV field index.
    Index(usize),
    /// `key=value` pair with this key.
    Key(String),
}

impl FieldSelector {
    /// Parse a `--thrust-field` flag: empty → bare, an integer → CSV index, else a key.
    pub fn parse(s: &str) -> FieldSelector {
        let s = s.trim();
        if s.is_empty() {
            FieldSelector::Bare
        } else if let Ok(i) = s.parse::<usize>() {
            FieldSelector::Index(i)
        } else {
            FieldSelector::Key(s.to_owned())
        }
    }
}

/// Errors of the load-cell layer.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LoadCellError {
    /// The line does not hold the selected field as a number.
    #[error("load-cell line {line}: expected {expected}, got {text:?}")]
    BadLine {
        /// 1-based line number.
        line: u64,
        /// What was expected.
        expected: String,
        /// The line (trimmed, at most 80 characters).
        text: String,
    },
    /// A calibration file problem.
    #[error("{path}: {message}")]
    File {
        /// File path.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// Calibration from readings that cannot give a scale.
    #[error("load-cell calibration: {0}")]
    Calibration(String),
}

/// Extract the selected reading from one line (`line_no` for the message).
pub fn parse_line(text: &str, sel: &FieldSelector, line_no: u64) -> Result<f64, LoadCellError> {
    let t = text.trim();
    let bad = |expected: &str| LoadCellError::BadLine {
        line: line_no,
        expected: expected.to_owned(),
        text: t.chars().take(80).collect(),
    };
    let field = match sel {
        FieldSelector::Bare => Some(t),
        FieldSelector::Index(i) => t.split(',').nth(*i).map(str::trim),
        FieldSelector::Key(k) => t
            .split([' ', ',', ';', '\t'])
            .filter_map(|kv| kv.split_once('='))
            .find(|(key, _)| key.trim() == k)
            .map(|(_, v)| v.trim()),
    };
    let expected = match sel {
        FieldSelector::Bare => "a number".to_owned(),
        FieldSelector::Index(i) => format!("a number in CSV field {i}"),
        FieldSelector::Key(k) => format!("{k}=<number>"),
    };
    field
        .and_then(|f| f.parse::<f64>().ok())
        .filter(|v| v.is_finite())
        .ok_or_else(|| bad(&expected))
}

/// Unit of the values on the load-cell line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReadingUnit {
    /// Raw amplifier counts (needs a [`LoadCellCal`]).
    Counts,
    /// Newtons.
    N,
    /// Kilogram-force (a scale showing "kg").
    Kgf,
    /// Gram-force (a scale showing "g").
    Gf,
    /// Pound-force.
    Lbf,
}

impl ReadingUnit {
    /// Parse `counts`, `N`, `kgf`/`kg`, `gf`/`g`, `lbf`/`lb`.
    pub fn parse(s: &str) -> Option<ReadingUnit> {
        match s.trim().to_ascii_lowercase().as_str() {
            "counts" | "raw" => Some(ReadingUnit::Counts),
            "n" => Some(ReadingUnit::N),
            "kgf" | "kg" => Some(ReadingUnit::Kgf),
            "gf" | "g" => Some(ReadingUnit::Gf),
            "lbf" | "lb" => Some(ReadingUnit::Lbf),
            _ => None,
        }
    }

    /// Newtons per unit (`None` for counts).
    pub fn newtons_per_unit(self) -> Option<f64> {
        match self {
            ReadingUnit::Counts => None,
            ReadingUnit::N => Some(1.0),
            ReadingUnit::Kgf => Some(units::N_PER_KGF),
            ReadingUnit::Gf => Some(units::N_PER_GF),
            ReadingUnit::Lbf => Some(units::N_PER_LBF),
        }
    }
}

/// Tare and scale of a raw-count load cell: `F = (counts − tare_counts) · scale_n_per_count`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoadCellCal {
    /// Reading with no load, counts.
    pub tare_counts: f64,
    /// Newtons per count.
    pub scale_n_per_count: f64,
}

impl LoadCellCal {
    /// From the mean reading with no load and the mean reading with a known mass hanging
    /// (or a known force pushing) on the cell.
    pub fn from_known_mass(
        tare_counts: f64,
        loaded_counts: f64,
        mass_kg: f64,
    ) -> Result<LoadCellCal, LoadCellError> {
        let d = loaded_counts - tare_counts;
        if !(d.is_finite() && d.abs() > 0.0 && mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(LoadCellError::Calibration(format!(
                "loaded reading {loaded_counts} equals the tare {tare_counts} (or the mass {mass_kg} kg is not positive)"
            )));
        }
        Ok(LoadCellCal {
            tare_counts,
            scale_n_per_count: mass_kg * units::G0 / d,
        })
    }

    /// Force from a raw reading, N.
    pub fn force_n(&self, counts: f64) -> f64 {
        (counts - self.tare_counts) * self.scale_n_per_count
    }

    /// Read a `cell.toml` written by [`LoadCellCal::save`].
    pub fn load(path: &Path) -> Result<LoadCellCal, LoadCellError> {
        let err = |m: String| LoadCellError::File {
            path: path.display().to_string(),
            message: m,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let cal: LoadCellCal = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
        if !(cal.scale_n_per_count.is_finite()
            && cal.scale_n_per_count != 0.0
            && cal.tare_counts.is_finite())
        {
            return Err(err("scale_n_per_count must be a non-zero number".into()));
        }
        Ok(cal)
    }

    /// Write as TOML.
    pub fn save(&self, path: &Path) -> Result<(), LoadCellError> {
        let text = toml::to_string(self).map_err(|e| LoadCellError::Calibration(e.to_string()))?;
        std::fs::write(path, text).map_err(|e| LoadCellError::File {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }
}

/// Converts readings to newtons: a fixed unit, or counts through a calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceScale {
    /// Values in a unit; multiply by N per unit.
    Unit(f64),
    /// Raw counts through a calibration.
    Counts(LoadCellCal),
}

impl ForceScale {
    /// Force in newtons of a reading.
    pub fn force_n(&self, reading: f64) -> f64 {
        match self {
            ForceScale::Unit(k) => reading * k,
            ForceScale::Counts(c) => c.force_n(reading),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_formats() {
        assert_eq!(parse_line(" 1234.5\r", &FieldSelector::Bare, 1), Ok(1234.5));
        assert_eq!(
            parse_line("17,1234.5,22.1", &FieldSelector::parse("1"), 2),
            Ok(1234.5)
        );
        assert_eq!(
            parse_line("t=17 w=-3.25;x=1", &FieldSelector::parse("w"), 3),
            Ok(-3.25)
        );
        let e = parse_line("HX711 ready", &FieldSelector::Bare, 4).unwrap_err();
        assert_eq!(
            e.to_string(),
            "load-cell line 4: expected a number, got \"HX711 ready\""
        );
        assert!(parse_line("1,2", &FieldSelector::Index(5), 5).is_err());
        assert!(parse_line("w=nan", &FieldSelector::parse("w"), 6).is_err());
    }

    #[test]
    fn known_mass_calibration() {
        // 1.000 kg on the cell moves the reading from 8_000 to 108_000 counts:
        // scale = 9.80665 N / 100_000 counts.
        let cal = LoadCellCal::from_known_mass(8_000.0, 108_000.0, 1.0).unwrap();
        assert!((cal.scale_n_per_count - 9.80665e-5).abs() < 1e-18);
        assert!((cal.force_n(58_000.0) - 0.5 * 9.80665).abs() < 1e-12);
        assert!(LoadCellCal::from_known_mass(5.0, 5.0, 1.0).is_err());
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("cell.toml");
        cal.save(&p).unwrap();
        assert_eq!(LoadCellCal::load(&p).unwrap(), cal);
        assert_eq!(
            ReadingUnit::parse("kg").unwrap().newtons_per_unit(),
            Some(9.80665)
        );
    }
}
