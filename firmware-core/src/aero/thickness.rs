//! Wing thickness near the ground: the image of the thin-wing source sheet.
//!
//! Thin-wing theory splits a wing into its mean surface (the vortex lattice) and a source sheet
//! of strength σ = 2 V dy_t/dx that makes the thickness (Katz & Plotkin, *Low-Speed
//! Aerodynamics*, 2nd ed., §4.3 and §12.1, the symmetric "thickness problem"). Out of ground
//! effect the planar sheet induces no normal velocity on the mean surface, so thickness does
//! not change the lift (the classical result). Near the ground its image (the same sources
//! mirrored about z = 0) does: the image of the sources near the leading edge blows up on the
//! front of the wing and the image sinks aft pull down on the rear, the "venturi" suction of
//! thick sections in ground effect that lowers the lift at small angles and clearances (seen in
//! tunnel tests of symmetric sections, e.g. Ahmed & Sharma, *Exp. Thermal Fluid Sci.* 29, 2005).
//! The real sheet's own normal-wash on the mean surface is neglected (zero for a planar wing).
//! Linear thin-wing theory: the sources enter the boundary condition (so they change the ring
//! strengths, hence lift, moment and induced drag alike in the near field and the Trefftz
//! plane), not the force on the bound vortices; that product is second order and, without the
//! Lagally force on the sources themselves, would show as a spurious drag or thrust.
//!
//! Discretisation: each lattice ring (i, j) of a wing strip (not the endplates, taken as thin
//! plates) carries [`SUB`] point sources on its chordwise mid-line, each the source content of
//! its chord interval, Q = 2 V Δy_t c Δs (V = 1, c the strip's mean chord, Δs its width); the
//! first ring also takes the leading-edge interval ahead of it, so Σ Q over a strip is
//! 2 (y_t(1) − y_t(0)) c Δs (the small trailing-edge gap of the NACA form). Units: m, m³/s per
//! unit freestream speed. No heap: the caller's buffer, a short buffer is an error value.

use super::AeroError;
use super::geometry::{Attitude, Builder, GridSpec, SurfaceSpec, layout, rotate_pitch};
use super::kernel::inv_sqrt;
use super::vec3::Vec3;

/// Point sources per lattice ring. One is enough: with 1, 2 and 4 the Jung validation RMS
/// agrees to 0.1 % in C_L and 0.8 % in C_D at 8x16, and to 0.1 % at 16x32.
pub const SUB: usize = 1;

/// A point source: position (ground frame, m) and strength (m³/s per unit freestream speed).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Source {
    /// Position, ground frame, m.
    pub pos: Vec3,
    /// Strength Q (volume flow), m³/s per m/s of freestream.
    pub q: f64,
}

/// Number of sources [`sources`] writes for this surface and grid.
pub fn count(spec: &SurfaceSpec, grid: &GridSpec) -> Result<usize, AeroError> {
    let lay = layout(spec, grid)?;
    Ok(if spec.section.t > 0.0 {
        (lay.n_strips - 2 * lay.endplate) * lay.nc * SUB
    } else {
        0
    })
}

/// Write the thickness sources of `spec` on `grid` at attitude `att` into `out` (the same
/// placement as [`super::geometry::build`]); returns how many were written.
pub fn sources(
    spec: &SurfaceSpec,
    grid: &GridSpec,
    att: &Attitude,
    out: &mut [Source],
) -> Result<usize, AeroError> {
    let n = count(spec, grid)?;
    if out.len() < n {
        return Err(AeroError::BufferTooSmall { needed: n });
    }
    if n == 0 {
        return Ok(0);
    }
    let lay = layout(spec, grid)?;
    let b = Builder { spec, grid, lay };
    let pivot = spec.root_te();
    let inc = |p: Vec3| pivot + rotate_pitch(p - pivot, spec.incidence);
    let sec = spec.section;
    let mut w = 0;
    for j in lay.endplate..lay.n_strips - lay.endplate {
        let (s0, s1) = (b.station(j), b.station(j + 1));
        let width = libm::sqrt(
            (s1.le.y - s0.le.y) * (s1.le.y - s0.le.y) + (s1.le.z - s0.le.z) * (s1.le.z - s0.le.z),
        );
        let chord = 0.5 * (s0.chord + s1.chord);
        for i in 0..lay.nc {
            let x0 = if i == 0 { 0.0 } else { b.node_xi(i) };
            let x1 = b.node_xi(i + 1);
            let ring0 = b.node_xi(i);
            for k in 0..SUB {
                let u0 = ring0 + (x1 - ring0) * k as f64 / SUB as f64;
                let u1 = ring0 + (x1 - ring0) * (k + 1) as f64 / SUB as f64;
                let from = if k == 0 { x0 } else { u0 };
                let q = 2.0 * (sec.half_thickness(u1) - sec.half_thickness(from)) * chord * width;
                let xm = 0.5 * (u0 + u1);
                let p = b.point(&s0, xm).lerp(b.point(&s1, xm), 0.5);
                out[w] = Source {
                    pos: att.to_ground(inc(p)),
                    q,
                };
                w += 1;
            }
        }
    }
    Ok(w)
}

/// Velocity at `p` induced by the images (about the ground plane z = 0) of `sources`:
/// Σ Q (p − p') / (4π |p − p'|³), p' the mirrored source position.
#[inline(always)]
pub fn image_velocity(sources: &[Source], p: Vec3) -> Vec3 {
    let mut v = Vec3::ZERO;
    for s in sources {
        let r = Vec3::new(p.x - s.pos.x, p.y - s.pos.y, p.z + s.pos.z);
        let inv = inv_sqrt(r.norm2() + 1e-300);
        v += r * (s.q * super::kernel::INV_4PI * inv * inv * inv);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::geometry::Spacing;
    use crate::aero::naca::Naca4;
    use std::vec;

    #[test]
    fn strip_source_content_is_the_thickness_closure() {
        // Σ Q over the wing = 2 (y_t(1) − y_t(0)) c b: NACA 0012 trailing-edge half-thickness
        // y_t(1) = 5 · 0.12 · (0.2969 − 0.1260 − 0.3516 + 0.2843 − 0.1015) = 0.00126 c.
        let spec = SurfaceSpec::planar(2.0, 1.0, 1.0, Naca4::parse(b"0012").unwrap());
        let grid = GridSpec {
            chordwise: 6,
            spanwise: 8,
            endplate: 0,
            chord_spacing: Spacing::Cosine,
            span_spacing: Spacing::Cosine,
        };
        let att = Attitude {
            pitch: 0.0,
            pivot: spec.root_te(),
            height: 0.1,
        };
        let n = count(&spec, &grid).unwrap();
        let mut out = vec![Source::default(); n];
        assert_eq!(sources(&spec, &grid, &att, &mut out).unwrap(), n);
        let total: f64 = out.iter().map(|s| s.q).sum();
        assert!((total - 2.0 * 0.00126 * 2.0).abs() < 1e-12, "{total}");
        // Sources ahead of the maximum thickness (x = 0.3 c), sinks behind it.
        assert!(out[0].q > 0.0 && out[n / 8 - 1].q < 0.0);
        // Image of a source below the ground pushes up on a point above it.
        let v = image_velocity(&out[..1], out[0].pos);
        assert!(v.z > 0.0 && v.x.abs() < 1e-12);
        // A thin section has none.
        let plate = SurfaceSpec::planar(2.0, 1.0, 1.0, Naca4::parse(b"0000").unwrap());
        assert_eq!(count(&plate, &grid).unwrap(), 0);
    }
}
