//! Biot–Savart kernels for straight vortex segments, with a core cut-off.
//!
//! Unit circulation (Γ = 1 m²/s); multiply by Γ. A segment A→B carries vorticity along A→B
//! (right-hand rule). Source: Katz & Plotkin, *Low-Speed Aerodynamics* (2nd ed., 2001),
//! eq. 2.72 (finite segment) and its limit B → ∞ (semi-infinite segment).
//!
//! Core cut-off: the squared distance from the segment's line, |r1×r2|²/|r0|², is replaced by
//! d² + ε² (ε = `core`, metres). A point on the line of a segment (including the midpoint of
//! the segment itself) gets exactly zero, a point at a node gets zero, nothing returns NaN or
//! infinity for finite input. This is the "core cut-off" of issue 5; ε is set by the caller
//! (the lattice uses 1e-6 of the reference chord, far below a panel size, so results do not
//! depend on it).

use super::vec3::Vec3;

/// 1/(4π).
pub const INV_4PI: f64 = 1.0 / (4.0 * core::f64::consts::PI);
/// 1/(2π).
pub const INV_2PI: f64 = 1.0 / (2.0 * core::f64::consts::PI);

/// Tiny guard against 0/0 at a node (m²); far below any squared length used.
const GUARD: f64 = 1e-300;

/// Velocity at `p` of a unit vortex segment from `a` to `b`.
#[inline]
pub fn segment(p: Vec3, a: Vec3, b: Vec3, core: f64) -> Vec3 {
    let r1 = p - a;
    let r2 = p - b;
    let n1 = libm::sqrt(r1.norm2() + GUARD);
    let n2 = libm::sqrt(r2.norm2() + GUARD);
    segment_pre(r1, 1.0 / n1, r2, 1.0 / n2, core)
}

/// [`segment`] with the node vectors `r1 = p − a`, `r2 = p − b` and their inverse lengths
/// precomputed (the lattice shares them between the segments meeting at a node).
#[inline]
pub fn segment_pre(r1: Vec3, inv1: f64, r2: Vec3, inv2: f64, core: f64) -> Vec3 {
    let r0 = r1 - r2; // = b − a
    let c = r1.cross(r2);
    let den = c.norm2() + core * core * r0.norm2() + GUARD;
    let k = INV_4PI * (r0.dot(r1 * inv1 - r2 * inv2)) / den;
    c * k
}

/// Velocity at `p` of a unit semi-infinite vortex starting at `a` and running along the unit
/// vector `dir` to infinity (vorticity along `dir`).
#[inline]
pub fn semi_infinite(p: Vec3, a: Vec3, dir: Vec3, core: f64) -> Vec3 {
    let r = p - a;
    let inv = 1.0 / libm::sqrt(r.norm2() + GUARD);
    semi_infinite_pre(r, inv, dir, core)
}

/// [`semi_infinite`] with `r = p − a` and `1/|r|` precomputed.
#[inline]
pub fn semi_infinite_pre(r: Vec3, inv: f64, dir: Vec3, core: f64) -> Vec3 {
    let c = dir.cross(r);
    let den = c.norm2() + core * core + GUARD;
    c * (INV_4PI * (1.0 + dir.dot(r) * inv) / den)
}

/// Trefftz-plane kernel: in-plane velocity (v_y, v_z) at (y, z) of an infinite unit line vortex
/// through (y0, z0) with its vorticity along +x; 2D point vortex with the same core cut-off.
#[inline]
pub fn line_vortex_2d(y: f64, z: f64, y0: f64, z0: f64, core: f64) -> (f64, f64) {
    let dy = y - y0;
    let dz = z - z0;
    let k = INV_2PI / (dy * dy + dz * dz + core * core + GUARD);
    (-dz * k, dy * k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_segment_matches_infinite_line_limit() {
        // A long segment along y seen from its middle at distance d: |v| → 1/(2π d).
        let d = 0.3;
        let v = segment(
            Vec3::new(d, 0.0, 0.0),
            Vec3::new(0.0, -1e5, 0.0),
            Vec3::new(0.0, 1e5, 0.0),
            0.0,
        );
        assert!((v.norm() - INV_2PI / d).abs() < 1e-9);
        // Right-hand rule: vorticity +y, point at +x → velocity −z.
        assert!(v.z < 0.0 && v.x.abs() < 1e-15 && v.y.abs() < 1e-15);
        // Half of the infinite line from a semi-infinite one, seen abeam of its start.
        let s = semi_infinite(
            Vec3::new(d, 0.0, 0.0),
            Vec3::ZERO,
            Vec3::new(0.0, 1.0, 0.0),
            0.0,
        );
        assert!((s.norm() - 0.5 * INV_2PI / d).abs() < 1e-12);
        // The 2D kernel has the same sign convention (vorticity along +x).
        let (vy, vz) = line_vortex_2d(0.0, d, 0.0, 0.0, 0.0);
        let v3 = segment(
            Vec3::new(0.0, 0.0, d),
            Vec3::new(-1e5, 0.0, 0.0),
            Vec3::new(1e5, 0.0, 0.0),
            0.0,
        );
        assert!((vy - v3.y).abs() < 1e-9 && (vz - v3.z).abs() < 1e-9);
    }

    #[test]
    fn cut_off_is_finite_on_the_line_and_at_nodes() {
        let a = Vec3::new(0.0, 0.0, 0.0);
        let b = Vec3::new(0.0, 1.0, 0.0);
        for p in [a, b, Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.0, 3.0, 0.0)] {
            let v = segment(p, a, b, 1e-6);
            assert_eq!(v, Vec3::ZERO);
        }
        let v = semi_infinite(a, a, Vec3::new(1.0, 0.0, 0.0), 1e-6);
        assert_eq!(v, Vec3::ZERO);
    }
}
