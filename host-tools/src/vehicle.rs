//! `vehicle.toml`: the description of the craft under test.
//!
//! The file is a TOML table of sections. This module owns the top level and the sections the
//! replay path needs (`[motors]`, `[drag]`); the physics sections (`[hull]`, `[wing]`,
//! `[stability]`, `[checks]`, ...) are typed by the module that uses them and read through
//! [`Vehicle::section`], so each section has one home. Every value is SI unless its key says
//! otherwise (`_deg`, `_kn`).

use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde::de::DeserializeOwned;

/// Errors loading or reading a vehicle file; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The file could not be read.
    #[error("{path}: cannot read vehicle file: {source}")]
    Io {
        /// File path.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// TOML syntax or type error (the message carries line and column).
    #[error("{path}: {message}")]
    Parse {
        /// File path.
        path: PathBuf,
        /// Parser message with line/column.
        message: String,
    },
    /// A section has the wrong shape or an invalid value.
    #[error("{path}: section [{section}]: {message}")]
    Section {
        /// File path.
        path: PathBuf,
        /// Section name.
        section: String,
        /// What is wrong.
        message: String,
    },
}

/// One motor/ESC channel.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotorSection {
    /// Telemetry channel this motor's ESC reports on.
    pub channel: u8,
    /// Motor magnet poles (not pairs).
    #[serde(default = "default_poles")]
    pub poles: u16,
    /// Motor revolutions per fan revolution.
    #[serde(default = "default_gear")]
    pub gear_ratio: f64,
}

fn default_poles() -> u16 {
    14
}
fn default_gear() -> f64 {
    1.0
}

/// `[drag]`: how measured thrust becomes drag.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DragSection {
    /// Thrust-to-resistance factor (thesis eq. l, T_T = R_T × Mfactor).
    pub mfactor: f64,
}

/// The parsed file: typed top-level sections plus the raw table for the others.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Where it was read from (for error messages).
    pub path: PathBuf,
    /// Free-text name.
    pub name: Option<String>,
    /// Mass of the craft, kg.
    pub mass_kg: Option<f64>,
    /// Motors, one entry per ESC channel (`[[motors]]`).
    pub motors: Vec<MotorSection>,
    /// `[drag]`.
    pub drag: Option<DragSection>,
    table: toml::Table,
}

impl Vehicle {
    /// Read and parse a vehicle file.
    pub fn load(path: &Path) -> Result<Vehicle, VehicleError> {
        let text = std::fs::read_to_string(path).map_err(|source| VehicleError::Io {
            path: path.to_owned(),
            source,
        })?;
        Vehicle::parse(&text, path)
    }

    /// Parse vehicle text; `path` is only used in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Vehicle, VehicleError> {
        let table: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| VehicleError::Parse {
                    path: path.to_owned(),
                    message: e.to_string(),
                })?;
        let mut v = Vehicle {
            path: path.to_owned(),
            name: None,
            mass_kg: None,
            motors: Vec::new(),
            drag: None,
            table,
        };
        v.name = v.section("name")?;
        v.mass_kg = v.section("mass_kg")?;
        v.motors = v.section("motors")?.unwrap_or_default();
        v.drag = v.section("drag")?;
        if let Some(m) = v.mass_kg {
            if !(m.is_finite() && m > 0.0) {
                return Err(v.section_error("mass_kg", "must be a positive number of kg"));
            }
        }
        if let Some(d) = &v.drag {
            if !(d.mfactor.is_finite() && d.mfactor > 0.0) {
                return Err(v.section_error("drag", "mfactor must be a positive number"));
            }
        }
        for m in &v.motors {
            if m.poles < 2 || m.poles % 2 != 0 {
                return Err(v.section_error("motors", "poles must be an even number >= 2"));
            }
        }
        Ok(v)
    }

    /// Deserialize the top-level key `name` into `T`; `Ok(None)` when the key is absent.
    pub fn section<T: DeserializeOwned>(&self, name: &str) -> Result<Option<T>, VehicleError> {
        match self.table.get(name) {
            None => Ok(None),
            Some(value) => value
                .clone()
                .try_into()
                .map(Some)
                .map_err(|e: toml::de::Error| self.section_error(name, &e.to_string())),
        }
    }

    /// An error about section `name` of this file.
    pub fn section_error(&self, name: &str, message: &str) -> VehicleError {
        VehicleError::Section {
            path: self.path.clone(),
            section: name.to_owned(),
            message: message.trim().to_owned(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_motors_and_reports_bad_sections() {
        let text = "mass_kg = 5.4\n[drag]\nmfactor = 0.98\n[[motors]]\nchannel = 0\npoles = 12\n";
        let v = Vehicle::parse(text, Path::new("v.toml")).unwrap();
        assert_eq!(v.motors[0].poles, 12);
        assert_eq!(v.drag.unwrap().mfactor, 0.98);
        let bad = Vehicle::parse("[drag]\nmfactor = -1\n", Path::new("v.toml")).unwrap_err();
        assert!(bad.to_string().contains("v.toml: section [drag]"), "{bad}");
        let syntax = Vehicle::parse("[drag\n", Path::new("x.toml")).unwrap_err();
        assert!(syntax.to_string().starts_with("x.toml: "), "{syntax}");
    }
}
