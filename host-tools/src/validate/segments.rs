//! Reading the steady-segment CSV written by `wigbench replay`.
//!
//! Columns (by header name, any order, extra columns ignored): `speed_mps` and `drag_n` are
//! required; `start_s`, `end_s`, `duration_s`, `samples`, `speed_kn`, `rpm_mean`,
//! `thrust_total_n`, `drag_u_n` (uncertainty of the measured drag, N, the half-width the replay
//! reports) are optional and may be empty. Units as the names say. Errors name the file and the
//! line; nothing panics.

use std::path::{Path, PathBuf};

/// One steady segment of a free-running test.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// CSV line number (1-based, header = line 1).
    pub line: u64,
    /// Start time, s.
    pub start_s: Option<f64>,
    /// End time, s.
    pub end_s: Option<f64>,
    /// Mean speed, m/s.
    pub speed_mps: f64,
    /// Mean fan speed, rev/min.
    pub rpm_mean: Option<f64>,
    /// Total thrust, N.
    pub thrust_total_n: Option<f64>,
    /// Measured drag, N.
    pub drag_n: f64,
    /// Uncertainty of the measured drag, N.
    pub drag_u_n: Option<f64>,
}

/// Errors reading a segments file.
#[derive(Debug, thiserror::Error)]
pub enum SegmentsError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read segments: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// CSV syntax error.
    #[error("{path}: line {line}: {message}")]
    Csv {
        /// File.
        path: PathBuf,
        /// Line.
        line: u64,
        /// Parser message.
        message: String,
    },
    /// A required column is missing.
    #[error("{path}: header has no column {column:?} (columns needed: speed_mps, drag_n)")]
    MissingColumn {
        /// File.
        path: PathBuf,
        /// Column name.
        column: &'static str,
    },
    /// The check flags of a segment need its span.
    #[error(
        "{path}: line {line}: the segment has no start_s/end_s: the check flags need the segment's span (use the segments CSV of `wigbench replay`)"
    )]
    NoSpan {
        /// File.
        path: PathBuf,
        /// Line.
        line: u64,
    },
    /// A value is not a number.
    #[error("{path}: line {line}: column {column}: {value:?} is not {expected}")]
    Value {
        /// File.
        path: PathBuf,
        /// Line.
        line: u64,
        /// Column.
        column: String,
        /// Text.
        value: String,
        /// Expectation.
        expected: &'static str,
    },
}

/// Read segments from `path`.
pub fn read_segments(path: &Path) -> Result<Vec<Segment>, SegmentsError> {
    let file = std::fs::File::open(path).map_err(|source| SegmentsError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_segments(file, path)
}

/// Read segments from any reader; `path` is used in messages.
pub fn parse_segments<R: std::io::Read>(
    reader: R,
    path: &Path,
) -> Result<Vec<Segment>, SegmentsError> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(reader);
    let csv_err = |e: csv::Error| SegmentsError::Csv {
        path: path.to_owned(),
        line: e.position().map_or(1, |p| p.line()),
        message: e.to_string(),
    };
    let headers = rdr.headers().map_err(csv_err)?.clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let need = |name: &'static str| {
        col(name).ok_or(SegmentsError::MissingColumn {
            path: path.to_owned(),
            column: name,
        })
    };
    let speed_i = need("speed_mps")?;
    let drag_i = need("drag_n")?;
    let optional = ["start_s", "end_s", "rpm_mean", "thrust_total_n", "drag_u_n"].map(col);
    let mut out = Vec::new();
    for record in rdr.records() {
        let record = record.map_err(csv_err)?;
        let line = record.position().map_or(0, |p| p.line());
        let value = |i: usize, required: bool| -> Result<Option<f64>, SegmentsError> {
            let text = record.get(i).unwrap_or("");
            if text.is_empty() && !required {
                return Ok(None);
            }
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(SegmentsError::Value {
                    path: path.to_owned(),
                    line,
                    column: headers.get(i).unwrap_or("?").to_owned(),
                    value: text.to_owned(),
                    expected: "a finite number",
                }),
            }
        };
        let opt = |k: usize| -> Result<Option<f64>, SegmentsError> {
            match optional[k] {
                Some(i) => value(i, false),
                None => Ok(None),
            }
        };
        out.push(Segment {
            line,
            start_s: opt(0)?,
            end_s: opt(1)?,
            speed_mps: value(speed_i, true)?.unwrap_or(f64::NAN),
            rpm_mean: opt(2)?,
            thrust_total_n: opt(3)?,
            drag_n: value(drag_i, true)?.unwrap_or(f64::NAN),
            drag_u_n: opt(4)?,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_replay_columns_and_reports_lines() {
        let text = "start_s,end_s,duration_s,samples,speed_mps,speed_kn,rpm_mean,thrust_total_n,drag_n,drag_kgf,drag_u_n,extra\n\
                    0,5,5,50,4.115,8,4030,17.16,17.51,1.786,,x\n\
                    5,9,4,40,5.144,10,3895,16.37,16.70,1.703,0.4,y\n";
        let s = parse_segments(text.as_bytes(), Path::new("seg.csv")).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].drag_u_n, None);
        assert_eq!(s[1].drag_u_n, Some(0.4));
        assert_eq!(s[1].line, 3);
        assert_eq!(s[0].rpm_mean, Some(4030.0));
        let bad = "speed_mps,drag_n\n1,2\n3,abc\n";
        let e = parse_segments(bad.as_bytes(), Path::new("seg.csv")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "seg.csv: line 3: column drag_n: \"abc\" is not a finite number"
        );
        let e =
            parse_segments("speed_kn,drag_n\n1,2\n".as_bytes(), Path::new("s.csv")).unwrap_err();
        assert!(e.to_string().contains("no column \"speed_mps\""), "{e}");
        let e =
            parse_segments("speed_mps,drag_n\n1,2,3\n".as_bytes(), Path::new("s.csv")).unwrap_err();
        assert!(e.to_string().starts_with("s.csv: line 2"), "{e}");
    }
}
