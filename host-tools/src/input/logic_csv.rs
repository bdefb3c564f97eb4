//! Logic-analyser UART exports (the ArduPilot capture format, telemetry-formats.md §9.8):
//! a header `Time [s],Value,Parity Error,Framing Error`, then one byte per row:
//! `0.065625000,0x9B,,`. Columns are found by name (`Time [s]` and `Value` are required, the
//! two error columns optional). The value is `0x`-prefixed hex or decimal 0–255; the time is
//! seconds and must not decrease. A row with a non-empty parity/framing error cell is passed
//! on unchanged (the decoder's checksum judges the frame) and counted. Blank lines are
//! skipped; LF or CRLF.

use std::io::BufRead;
use std::path::{Path, PathBuf};

use super::{ByteSource, CHUNK_BYTES, Chunk, InputError, Position, read_line_bounded};

/// Longest accepted row, bytes.
const MAX_LINE: usize = 4096;

/// Does `head` start with the logic-analyser header?
pub(crate) fn looks_like_header(head: &[u8]) -> bool {
    let head = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
    head.len() >= 8 && head[..8].eq_ignore_ascii_case(b"Time [s]")
}

struct Columns {
    time: usize,
    value: usize,
    errors: [Option<usize>; 2],
    count: usize,
}

/// Streaming reader of logic-analyser CSV.
pub struct LogicCsvReader<R> {
    inner: R,
    path: PathBuf,
    line_no: u64,
    consumed: u64,
    line: Vec<u8>,
    columns: Option<Columns>,
    last_time: f64,
    uart_errors: u64,
}

impl<R: BufRead> LogicCsvReader<R> {
    /// Wrap a reader; `path` is used in messages.
    pub fn new(inner: R, path: &Path) -> Self {
        LogicCsvReader {
            inner,
            path: path.to_owned(),
            line_no: 0,
            consumed: 0,
            line: Vec::new(),
            columns: None,
            last_time: f64::NEG_INFINITY,
            uart_errors: 0,
        }
    }

    fn err(&self, message: impl Into<String>) -> InputError {
        InputError::content(&self.path, Position::Line(self.line_no), message)
    }

    fn parse_header(&self, line: &[u8]) -> Result<Columns, InputError> {
        let line = line.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(line);
        let names: Vec<String> = line
            .split(|&b| b == b',')
            .map(|n| String::from_utf8_lossy(n).trim().to_ascii_lowercase())
            .collect();
        let find = |want: &str| names.iter().position(|n| n == want);
        let expected = "expected the header `Time [s],Value,Parity Error,Framing Error`";
        let time = find("time [s]")
            .ok_or_else(|| self.err(format!("no `Time [s]` column: {expected}")))?;
        let value =
            find("value").ok_or_else(|| self.err(format!("no `Value` column: {expected}")))?;
        Ok(Columns {
            time,
            value,
            errors: [find("parity error"), find("framing error")],
            count: names.len(),
        })
    }

    fn parse_row(&mut self, line: &[u8], chunk: &mut Chunk) -> Result<(), InputError> {
        let Some(cols) = &self.columns else {
            return Ok(());
        };
        let mut cells: [&[u8]; 8] = [&[]; 8];
        let mut n = 0;
        for cell in line.split(|&b| b == b',') {
            if n < cells.len() {
                cells[n] = cell;
            }
            n += 1;
        }
        let needed = cols.time.max(cols.value) + 1;
        if n < needed {
            return Err(self.err(format!(
                "{n} fields, expected {} (time, value, errors)",
                cols.count
            )));
        }
        let get = |i: usize| -> &[u8] {
            if i < cells.len() {
                cells[i].trim_ascii()
            } else {
                &[]
            }
        };
        let time_text = get(cols.time);
        let time: f64 = std::str::from_utf8(time_text)
            .ok()
            .and_then(|t| t.parse().ok())
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| {
                self.err(format!(
                    "bad time {:?}: expected seconds",
                    String::from_utf8_lossy(time_text)
                ))
            })?;
        if time < self.last_time {
            return Err(self.err(format!(
                "time goes backwards ({time} s after {} s): expected non-decreasing times",
                self.last_time
            )));
        }
        let value_text = get(cols.value);
        let byte = parse_value(value_text).ok_or_else(|| {
            self.err(format!(
                "bad value {:?}: expected a byte as 0x00-0xFF or 0-255",
                String::from_utf8_lossy(value_text)
            ))
        })?;
        let flagged = cols
            .errors
            .iter()
            .flatten()
            .any(|&i| !matches!(get(i), b"" | b"0" | b"false" | b"False"));
        if flagged {
            self.uart_errors += 1;
        }
        self.last_time = time;
        chunk.push(byte, Some(time));
        Ok(())
    }
}

fn parse_value(text: &[u8]) -> Option<u8> {
    let text = std::str::from_utf8(text).ok()?;
    if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        if hex.is_empty() || hex.len() > 2 {
            return None;
        }
        u8::from_str_radix(hex, 16).ok()
    } else if !text.is_empty() && text.len() <= 3 && text.bytes().all(|b| b.is_ascii_digit()) {
        text.parse().ok()
    } else {
        None
    }
}

impl<R: BufRead> ByteSource for LogicCsvReader<R> {
    fn read_chunk(&mut self, chunk: &mut Chunk) -> Result<bool, InputError> {
        let mut read = 0;
        while read < CHUNK_BYTES {
            let (n, truncated) = read_line_bounded(&mut self.inner, &mut self.line, MAX_LINE)
                .map_err(|error| InputError::Io {
                    path: self.path.clone(),
                    error,
                })?;
            if n == 0 {
                if self.columns.is_none() {
                    return Err(self.err("empty file: expected the header `Time [s],Value,...`"));
                }
                return Ok(false);
            }
            self.line_no += 1;
            self.consumed += n as u64;
            read += n;
            if truncated {
                return Err(self.err(format!("row longer than {MAX_LINE} bytes")));
            }
            let line = std::mem::take(&mut self.line);
            let trimmed = line.trim_ascii();
            let result = if trimmed.is_empty() {
                Ok(())
            } else if self.columns.is_none() {
                self.parse_header(trimmed).map(|c| self.columns = Some(c))
            } else {
                self.parse_row(trimmed, chunk)
            };
            self.line = line;
            result?;
        }
        Ok(true)
    }

    fn file_bytes_read(&self) -> u64 {
        self.consumed
    }

    fn uart_errors(&self) -> u64 {
        self.uart_errors
    }

    fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_all(text: &str) -> Result<(Chunk, u64), InputError> {
        let mut r = LogicCsvReader::new(text.as_bytes(), Path::new("cap.csv"));
        let mut chunk = Chunk::default();
        while r.read_chunk(&mut chunk)? {}
        Ok((chunk, r.uart_errors()))
    }

    #[test]
    fn reads_rows_with_times_and_error_flags() {
        let text = "Time [s],Value,Parity Error,Framing Error\r\n\
                    0.065625000,0x9B,,\r\n0.065677,155,,\r\n\n0.0658,0x0a,,Error\r\n";
        let (c, errors) = read_all(text).unwrap();
        assert_eq!(c.bytes, vec![0x9B, 155, 0x0A]);
        assert_eq!(c.times, vec![Some(0.065625), Some(0.065677), Some(0.0658)]);
        assert_eq!(errors, 1);
    }

    #[test]
    fn errors_name_the_line() {
        let h = "Time [s],Value,Parity Error,Framing Error\n";
        let e = read_all(&format!("{h}0.1,0x9B,,\n0.2,0x1FF,,\n")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("cap.csv: line 3: bad value \"0x1FF\""),
            "{e}"
        );
        let e = read_all(&format!("{h}0.2,1,,\n0.1,2,,\n")).unwrap_err();
        assert!(e.to_string().contains("line 3: time goes backwards"), "{e}");
        let e = read_all(&format!("{h}abc,1,,\n")).unwrap_err();
        assert!(e.to_string().contains("line 2: bad time \"abc\""), "{e}");
        let e = read_all("Value,Time\n").unwrap_err();
        assert!(
            e.to_string().contains("line 1: no `Time [s]` column"),
            "{e}"
        );
        let e = read_all("").unwrap_err();
        assert!(e.to_string().contains("empty file"), "{e}");
        let e = read_all(&format!("{h}0.1\n")).unwrap_err();
        assert!(e.to_string().contains("line 2: 1 fields"), "{e}");
    }
}
