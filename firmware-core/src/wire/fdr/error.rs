//! Errors of the `.FDR` parser. Every variant names the 1-based line number of the input and
//! what was expected there.

use super::Name;

/// What went wrong, and where.
#[derive(Debug, Clone, PartialEq)]
pub enum FdrError {
    /// A header line is missing or is not what the format puts there.
    Expected {
        /// 1-based line number.
        line: u32,
        /// What the format puts on that line.
        expected: &'static str,
    },
    /// The input ended inside the header.
    TruncatedHeader {
        /// Number of lines read.
        lines: u32,
        /// The line that was still missing.
        expected: &'static str,
    },
    /// The setup line (line 2) has too few or too many numbers.
    SetupFieldCount {
        /// 1-based line number (2).
        line: u32,
        /// Numbers found.
        got: u32,
    },
    /// A header number (setup field or session range) is not a number.
    BadNumber {
        /// 1-based line number.
        line: u32,
        /// 0-based field index on that line.
        field: u32,
    },
    /// A column name is not UTF-8 or longer than the name capacity.
    BadColumnName {
        /// 1-based line number.
        line: u32,
        /// 0-based column index.
        index: u32,
        /// Name capacity, bytes.
        max_len: u32,
    },
    /// More columns than the fixed capacity.
    TooManyColumns {
        /// 1-based line number.
        line: u32,
        /// Column capacity.
        max: u32,
    },
    /// A data row has a different number of fields than the header has columns.
    FieldCount {
        /// 1-based line number.
        line: u32,
        /// Columns in the header.
        expected: u32,
        /// Fields in the row.
        got: u32,
    },
    /// A cell of a numeric column is not a decimal number.
    BadCell {
        /// 1-based line number.
        line: u32,
        /// 0-based column index.
        column: u32,
        /// Column name from the header.
        name: Name,
    },
    /// A text cell is not UTF-8 or the row's text does not fit [`super::MAX_ROW_TEXT`].
    BadText {
        /// 1-based line number.
        line: u32,
        /// 0-based column index.
        column: u32,
        /// Column name from the header.
        name: Name,
    },
    /// A line is longer than the line buffer; it was skipped.
    LineTooLong {
        /// 1-based line number.
        line: u32,
        /// Line buffer capacity, bytes.
        max: u32,
    },
    /// A data line arrived after the header failed to parse.
    NoHeader {
        /// 1-based line number.
        line: u32,
    },
}

impl FdrError {
    /// The 1-based line number the error refers to.
    pub fn line(&self) -> u32 {
        match *self {
            FdrError::Expected { line, .. }
            | FdrError::SetupFieldCount { line, .. }
            | FdrError::BadNumber { line, .. }
            | FdrError::BadColumnName { line, .. }
            | FdrError::TooManyColumns { line, .. }
            | FdrError::FieldCount { line, .. }
            | FdrError::BadCell { line, .. }
            | FdrError::BadText { line, .. }
            | FdrError::LineTooLong { line, .. }
            | FdrError::NoHeader { line } => line,
            FdrError::TruncatedHeader { lines, .. } => lines.saturating_add(1),
        }
    }
}

impl core::fmt::Display for FdrError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FdrError::Expected { line, expected } => write!(f, "line {line}: expected {expected}"),
            FdrError::TruncatedHeader { lines, expected } => write!(
                f,
                "line {}: input ends inside the header (after {lines} lines), expected {expected}",
                lines.saturating_add(1)
            ),
            FdrError::SetupFieldCount { line, got } => write!(
                f,
                "line {line}: expected the setup line with 28 to 32 numbers (28 or 29 seen in real files), found {got}"
            ),
            FdrError::BadNumber { line, field } => {
                write!(f, "line {line}: field {field} is not a number")
            }
            FdrError::BadColumnName {
                line,
                index,
                max_len,
            } => write!(
                f,
                "line {line}: column {index} name is not UTF-8 or longer than {max_len} bytes"
            ),
            FdrError::TooManyColumns { line, max } => {
                write!(f, "line {line}: more than {max} columns")
            }
            FdrError::FieldCount {
                line,
                expected,
                got,
            } => write!(
                f,
                "line {line}: expected {expected} fields (one per header column), found {got}"
            ),
            FdrError::BadCell { line, column, name } => write!(
                f,
                "line {line}: column {column} `{name}`: expected a decimal number"
            ),
            FdrError::BadText { line, column, name } => write!(
                f,
                "line {line}: column {column} `{name}`: expected UTF-8 text within {} bytes per row",
                super::MAX_ROW_TEXT
            ),
            FdrError::LineTooLong { line, max } => {
                write!(f, "line {line}: longer than {max} bytes, skipped")
            }
            FdrError::NoHeader { line } => {
                write!(
                    f,
                    "line {line}: data line skipped, the header did not parse"
                )
            }
        }
    }
}
