//! Bad input for the `.FDR` decoder: every error names the line and what was expected, the
//! decoder never panics and keeps the rows it already decoded. Inputs are the real export
//! `logs/eagletree/t600-1.fdr` (ETLOG `spec/data/`) with one line damaged; line numbers are
//! 1-based: header lines 1–7 (telemetry-formats.md §1.2), data row N on line N + 8.
mod fdr_util;

use fdr_util::{decode, read_log};
use firmware_core::stream::fdr::MAX_LINE;
use firmware_core::wire::fdr::FdrError;

/// t600-1.fdr with line `line_no` (1-based) replaced by `f(old line)`.
fn t600_with_line(line_no: usize, f: impl Fn(&str) -> String) -> Vec<u8> {
    let text = String::from_utf8(read_log("t600-1.fdr")).unwrap();
    let lines: Vec<String> = text
        .split('\n')
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line_no {
                f(l)
            } else {
                l.to_string()
            }
        })
        .collect();
    lines.join("\n").into_bytes()
}

/// The first `n` lines of t600-1.fdr, each with its LF.
fn t600_head(n: usize) -> Vec<u8> {
    let text = String::from_utf8(read_log("t600-1.fdr")).unwrap();
    text.split_inclusive('\n')
        .take(n)
        .collect::<String>()
        .into_bytes()
}

#[test]
fn truncated_header_after_line_3() {
    let d = decode(&t600_head(3));
    let e = d.decoder.header_error().cloned().unwrap();
    assert_eq!(
        e,
        FdrError::TruncatedHeader {
            lines: 3,
            expected: "the `All Sessions` range (two row indices)"
        }
    );
    assert_eq!(e.line(), 4);
    let msg = e.to_string();
    assert!(
        msg.contains("line 4") && msg.contains("All Sessions"),
        "{msg}"
    );
    assert!(d.decoder.header().is_none());
    assert!(d.rows.is_empty());
}

#[test]
fn truncated_inside_the_setup_line() {
    // The input stops in the middle of line 2: the partial line is read at flush and has too
    // few numbers for a setup line (§1.2: 28 or 29).
    let mut bytes = t600_head(1);
    bytes.extend_from_slice(b"0 0 0 255 1 0");
    let d = decode(&bytes);
    assert_eq!(
        d.decoder.header_error(),
        Some(&FdrError::SetupFieldCount { line: 2, got: 6 })
    );
}

#[test]
fn empty_input_is_a_truncated_header() {
    let d = decode(b"");
    assert_eq!(
        d.decoder.header_error(),
        Some(&FdrError::TruncatedHeader {
            lines: 0,
            expected: "the model name (line 1)"
        })
    );
}

#[test]
fn non_numeric_cell_names_line_and_column() {
    // Row 250 (line 258) has PackVolt*100 = 4282 (§1.6: 42.82 V); damage it to `42x2`.
    let bytes = t600_with_line(258, |l| l.replacen(" 4282 ", " 42x2 ", 1));
    let d = decode(&bytes);
    let e = FdrError::BadCell {
        line: 258,
        column: 8,
        name: "PackVolt*100".try_into().unwrap(),
    };
    assert_eq!(d.decoder.errors(), std::slice::from_ref(&e));
    let msg = e.to_string();
    assert!(
        msg.contains("line 258") && msg.contains("PackVolt*100"),
        "{msg}"
    );
    // Every other row is still decoded, and the bad line is counted with its bytes.
    assert_eq!(d.rows.len(), 691);
    assert_eq!(d.decoder.data_lines(), 692);
    assert_eq!(d.rows[250].0.milliseconds(), Some(25_100));
    assert_eq!(d.rows[250].1.index, 251);
    let s = firmware_core::stream::SampleSource::stats(&d.decoder);
    assert_eq!(s.frames_rejected, 1);
    assert_eq!(s.frames_accepted, 7 + 691);
    let bad_len = bytes.split(|&b| b == b'\n').nth(257).unwrap().len() as u64 + 1;
    assert_eq!(s.bytes_skipped, bad_len);
}

#[test]
fn wrong_field_count() {
    // Row 100 (line 108) with its last field (GPSUTC-ASCII) removed: 30 fields, header has 31.
    let bytes = t600_with_line(108, |l| l.rsplit_once(' ').unwrap().0.to_string());
    let d = decode(&bytes);
    assert_eq!(
        d.decoder.errors(),
        [FdrError::FieldCount {
            line: 108,
            expected: 31,
            got: 30
        }]
    );
    assert_eq!(d.rows.len(), 691);
}

#[test]
fn over_long_line_is_skipped_and_counted() {
    let bytes = t600_with_line(20, |_| "7".repeat(3 * MAX_LINE));
    let d = decode(&bytes);
    assert_eq!(
        d.decoder.errors(),
        [FdrError::LineTooLong {
            line: 20,
            max: MAX_LINE as u32
        }]
    );
    assert_eq!(d.rows.len(), 691);
    // Line 21 (row 13) is decoded normally right after it.
    assert_eq!(d.rows[12].1.line, 21);
}

#[test]
fn bad_header_line_stops_rows_but_names_the_line() {
    let bytes = t600_with_line(3, |_| "Some Sessions".to_string());
    let d = decode(&bytes);
    assert_eq!(
        d.decoder.header_error(),
        Some(&FdrError::Expected {
            line: 3,
            expected: "`All Sessions`"
        })
    );
    assert!(d.rows.is_empty() && d.samples.is_empty());
    let s = firmware_core::stream::SampleSource::stats(&d.decoder);
    // Lines 1-2 accepted; line 3 and every line after it rejected: the file has 699 lines
    // (7 header lines + 692 rows; 698 LFs, none after the last row).
    assert_eq!((s.frames_accepted, s.frames_rejected), (2, 697));
}

#[test]
fn bad_setup_number() {
    // Field [22] (interval) written as `1OO`.
    let bytes = t600_with_line(2, |l| l.replacen(" 100 73 ", " 1OO 73 ", 1));
    let d = decode(&bytes);
    assert_eq!(
        d.decoder.header_error(),
        Some(&FdrError::BadNumber { line: 2, field: 22 })
    );
}

#[test]
fn bad_session_range() {
    let bytes = t600_with_line(6, |_| "0".to_string());
    let d = decode(&bytes);
    let e = d.decoder.header_error().unwrap();
    assert_eq!(e.line(), 6);
    assert!(e.to_string().contains("session range"), "{e}");
}

#[test]
fn missing_column_header_line() {
    // Line 7 (the column names) removed: line 7 is now row 0, a line of numbers.
    let text = String::from_utf8(read_log("t600-1.fdr")).unwrap();
    let bytes: String = text
        .split_inclusive('\n')
        .enumerate()
        .filter(|(i, _)| *i != 6)
        .map(|(_, l)| l)
        .collect();
    let d = decode(bytes.as_bytes());
    assert_eq!(
        d.decoder.header_error(),
        Some(&FdrError::Expected {
            line: 7,
            expected: "the column header line (column names)"
        })
    );
    assert!(d.rows.is_empty());
}

#[test]
fn over_long_text_cell() {
    // Row 5 (line 13): GPSUTC-ASCII (column 30) replaced by 80 characters, more than the
    // row's text capacity.
    let bytes = t600_with_line(13, |l| {
        format!(
            "{} {}",
            l.rsplit_once(' ').unwrap().0,
            "1".repeat(40) + &"/".repeat(40)
        )
    });
    let d = decode(&bytes);
    let e = FdrError::BadText {
        line: 13,
        column: 30,
        name: "GPSUTC-ASCII".try_into().unwrap(),
    };
    assert_eq!(d.decoder.errors(), std::slice::from_ref(&e));
    assert!(e.to_string().contains("GPSUTC-ASCII"));
    assert_eq!(d.rows.len(), 691);
}
