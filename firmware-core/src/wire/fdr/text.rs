//! Byte-level text helpers shared by the `.FDR` header and row parsers: whitespace splitting
//! (runs of spaces/tabs/CR count as one separator, §1.5 pitfall 2), number parsing without
//! panics, and a `core::fmt::Write` adaptor over a byte slice for `emit`.

/// The whitespace-separated tokens of `line` (runs of whitespace never yield empty tokens).
pub fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> + Clone {
    line.split(|b| b.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
}

/// `line` without leading and trailing ASCII whitespace (including a CR left by CRLF).
pub fn trim(line: &[u8]) -> &[u8] {
    let start = line
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(line.len());
    let end = line
        .iter()
        .rposition(|b| !b.is_ascii_whitespace())
        .map_or(start, |p| p + 1);
    line.get(start..end).unwrap_or(&[])
}

/// `true` if the line holds nothing but whitespace.
pub fn is_blank(line: &[u8]) -> bool {
    line.iter().all(|b| b.is_ascii_whitespace())
}

/// A decimal integer token (optional sign, digits only).
pub fn parse_int(token: &[u8]) -> Option<i64> {
    let s = core::str::from_utf8(token).ok()?;
    s.parse::<i64>().ok()
}

/// A decimal number token: optional sign, digits, optional `.` and digits (no exponent, no
/// `inf`/`nan`, which `str::parse::<f64>` would accept). Returns the value and the number of
/// digits after the point.
pub fn parse_decimal(token: &[u8]) -> Option<(f64, u8)> {
    let body = match token.first() {
        Some(b'-' | b'+') => token.get(1..)?,
        _ => token,
    };
    let mut seen_digit = false;
    let mut decimals: Option<u8> = None;
    for &b in body {
        match b {
            b'0'..=b'9' => {
                seen_digit = true;
                if let Some(d) = decimals.as_mut() {
                    *d = d.saturating_add(1);
                }
            }
            b'.' if decimals.is_none() => decimals = Some(0),
            _ => return None,
        }
    }
    if !seen_digit {
        return None;
    }
    let s = core::str::from_utf8(token).ok()?;
    let v = s.parse::<f64>().ok()?;
    v.is_finite().then_some((v, decimals.unwrap_or(0)))
}

/// `core::fmt::Write` into a byte slice; remembers overflow instead of panicking.
pub struct SliceWriter<'a> {
    buf: &'a mut [u8],
    len: usize,
    overflow: bool,
}

impl<'a> SliceWriter<'a> {
    /// A writer at the start of `buf`.
    pub fn new(buf: &'a mut [u8]) -> Self {
        SliceWriter {
            buf,
            len: 0,
            overflow: false,
        }
    }

    /// Bytes written, or `None` if anything did not fit.
    pub fn finish(self) -> Option<usize> {
        (!self.overflow).then_some(self.len)
    }
}

impl core::fmt::Write for SliceWriter<'_> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let end = self.len.checked_add(s.len());
        match end.and_then(|e| self.buf.get_mut(self.len..e)) {
            Some(dst) => {
                dst.copy_from_slice(s.as_bytes());
                self.len += s.len();
                Ok(())
            }
            None => {
                self.overflow = true;
                Err(core::fmt::Error)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_of_spaces_are_one_separator() {
        // telemetry-formats.md §1.5 pitfall 2: `Amps*100 GForceX*100  GForceY*100`.
        let t: std::vec::Vec<&[u8]> = tokens(b"Amps*100 GForceX*100  GForceY*100\r").collect();
        assert_eq!(
            t,
            [&b"Amps*100"[..], &b"GForceX*100"[..], &b"GForceY*100"[..]]
        );
        assert_eq!(trim(b"  T-Rex 600 \r"), b"T-Rex 600");
        assert_eq!(trim(b" \r"), b"");
    }

    #[test]
    fn decimals_are_strict() {
        assert_eq!(parse_decimal(b"0.000000000000"), Some((0.0, 12)));
        assert_eq!(parse_decimal(b"-4596"), Some((-4596.0, 0)));
        assert_eq!(parse_decimal(b"6.93"), Some((6.93, 2)));
        for bad in [
            &b"nan"[..],
            b"inf",
            b"1e5",
            b"-",
            b".",
            b"1.2.3",
            b"12a",
            b"",
        ] {
            assert_eq!(parse_decimal(bad), None, "{bad:?}");
        }
        assert_eq!(parse_int(b"-2731"), Some(-2731));
        assert_eq!(parse_int(b"1.0"), None);
    }
}
