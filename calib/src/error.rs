//! Typed errors of the calib crate. Every variant that comes from a file names the file and,
//! where it applies, the 1-based line and the column.

use std::path::PathBuf;

/// Everything that can go wrong while reading rig data, fitting or loading a calibration.
#[derive(Debug, thiserror::Error)]
pub enum CalibError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// The CSV layer failed (bad quoting, invalid UTF-8 ...).
    #[error("{}:{line}: malformed CSV: {message}", path.display())]
    Csv {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// What the CSV reader said.
        message: String,
    },
    /// The file has no header line or no data lines.
    #[error("{}: {what}", path.display())]
    Empty {
        /// File.
        path: PathBuf,
        /// What is missing.
        what: String,
    },
    /// A column the fit needs is not in the header.
    #[error("{}:1: no {role} column{}; columns are: {available}", path.display(), wanted.as_ref().map(|w| format!(" named `{w}`")).unwrap_or_default())]
    MissingColumn {
        /// File.
        path: PathBuf,
        /// `rpm` or `thrust`.
        role: &'static str,
        /// Name asked for by flag, if any.
        wanted: Option<String>,
        /// Header names, comma separated.
        available: String,
    },
    /// Several columns qualify and the choice would be a guess.
    #[error("{}:1: several {role} columns ({candidates}); choose one with {flag}", path.display())]
    AmbiguousColumn {
        /// File.
        path: PathBuf,
        /// `rpm` or `thrust`.
        role: &'static str,
        /// The candidates.
        candidates: String,
        /// The flag that chooses.
        flag: &'static str,
    },
    /// A unit in a header or flag is not known.
    #[error("{}: unknown {kind} unit `{unit}` (column `{column}`); known: {known}", path.display())]
    UnknownUnit {
        /// File (or `<flags>`).
        path: PathBuf,
        /// Column name.
        column: String,
        /// `speed` or `force`.
        kind: &'static str,
        /// The unit text.
        unit: String,
        /// Accepted spellings.
        known: &'static str,
    },
    /// A cell is not a number.
    #[error("{}:{line}: column `{column}`: `{value}` is not a number", path.display())]
    NotNumeric {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// Column name.
        column: String,
        /// Cell text.
        value: String,
    },
    /// A value is out of its physical domain (negative RPM, non-finite ...).
    #[error("{}:{line}: column `{column}`: {message}", path.display())]
    BadValue {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// Column name.
        column: String,
        /// What is wrong.
        message: String,
    },
    /// Thrust falls as RPM rises: the unit, the sign convention or the column is wrong.
    #[error("{}: thrust in column `{column}` decreases with RPM (rank correlation {rho:.3}); wrong sign convention or column? (use --negate-thrust for a stand that logs pull as negative)", path.display())]
    NotMonotonic {
        /// File.
        path: PathBuf,
        /// Thrust column.
        column: String,
        /// Spearman rank correlation of thrust with RPM.
        rho: f64,
    },
    /// Fewer usable points than the model has parameters (plus one for the residual variance).
    #[error("{}: model `{model}` has {params} parameters but only {points} points; need at least {}", path.display(), params + 1)]
    TooFewPoints {
        /// File.
        path: PathBuf,
        /// Model name.
        model: String,
        /// Parameters.
        params: usize,
        /// Points available.
        points: usize,
    },
    /// The design is rank deficient (e.g. all RPM equal).
    #[error("{}: model `{model}` cannot be fitted: {message}", path.display())]
    Singular {
        /// File.
        path: PathBuf,
        /// Model name.
        model: String,
        /// Why.
        message: String,
    },
    /// A model name, expression or flag value is not understood.
    #[error("{0}")]
    Usage(String),
    /// A calibration file is malformed or inconsistent.
    #[error("{}: {message}", path.display())]
    CalibFile {
        /// File.
        path: PathBuf,
        /// What is wrong (names the key).
        message: String,
    },
}
