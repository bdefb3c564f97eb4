//! The KISS framer's chunk fast path: locked, back-to-back telemetry decoded straight from
//! the caller's slice. Four frames are checked per step with four independent CRC-8 chains
//! (the table lookups of one frame depend on each other; four chains keep the core busy).
//! Produces exactly what the byte-wise rules R2 would: it only runs when the framer is locked
//! with nothing buffered or queued, accepts only candidate windows, and stops at the first
//! window that is not one (the byte-wise state machine then takes over from that byte).

use super::{KissFrame, KissFramer, candidate};
use crate::checksum::CRC8_07_TABLE;
use crate::stream::Framed;
use crate::wire::kiss::{TELEMETRY_LEN, TelemetryRepr};

const L: usize = TELEMETRY_LEN;

#[inline(always)]
fn crc4(c: &[u8; 4 * L]) -> [u8; 4] {
    let t = &CRC8_07_TABLE;
    let (mut a, mut b, mut d, mut e) = (0u8, 0u8, 0u8, 0u8);
    let mut i = 0;
    while i < L - 1 {
        a = t[(a ^ c[i]) as usize];
        b = t[(b ^ c[L + i]) as usize];
        d = t[(d ^ c[2 * L + i]) as usize];
        e = t[(e ^ c[3 * L + i]) as usize];
        i += 1;
    }
    [a, b, d, e]
}

/// Decode as many whole candidate frames from the front of `bytes` as possible; returns the
/// number of bytes consumed (a multiple of 10).
pub(super) fn run(
    framer: &mut KissFramer,
    bytes: &[u8],
    on_frame: &mut impl FnMut(Framed<KissFrame>),
) -> usize {
    let mut used = 0;
    let mut quads = bytes.chunks_exact(4 * L);
    'quad: for q in &mut quads {
        let Ok(q) = <&[u8; 4 * L]>::try_from(q) else {
            break;
        };
        let crcs = crc4(q);
        let mut reprs = [TelemetryRepr::default(); 4];
        for (k, repr) in reprs.iter_mut().enumerate() {
            let Some(w) = q
                .get(k * L..(k + 1) * L)
                .and_then(|w| <&[u8; L]>::try_from(w).ok())
            else {
                break 'quad;
            };
            let r = TelemetryRepr::from_bytes_unchecked_crc(w);
            if crcs[k] != w[L - 1] || !r.is_plausible() {
                break 'quad;
            }
            *repr = r;
        }
        for r in reprs {
            framer.accept_fast(r, on_frame);
        }
        used += 4 * L;
    }
    // Up to three single frames after the last whole quad (or where a quad failed).
    let mut singles = bytes.get(used..).unwrap_or(&[]).chunks_exact(L);
    for w in &mut singles {
        let Ok(w) = <&[u8; L]>::try_from(w) else {
            break;
        };
        match candidate(w) {
            Ok(r) => {
                framer.accept_fast(r, on_frame);
                used += L;
            }
            Err(_) => break,
        }
    }
    framer.stats.bytes_in = framer.stats.bytes_in.saturating_add(used as u64);
    used
}
