//! Loads from the solved ring strengths: Kutta–Joukowski forces on the bound segments
//! (near field), the Trefftz-plane lift and induced drag (far field), the pitching moment and
//! coefficients.
//!
//! Everything is per unit density and unit freestream speed (ρ = 1 kg/m³, V = 1 m/s), so a
//! force F here becomes a coefficient as F / (½ S) and a moment as M / (½ S c). Ground frame:
//! x along the wake legs (the freestream), y starboard, z up; the pitching moment M_y is
//! positive nose-up.
//!
//! Modelling choice (equations.md §3: which segments carry force matters in ground effect):
//! [`ForceSegments::Spanwise`] applies F = ρ V × Γ l on the spanwise (bound) segments only;
//! [`ForceSegments::All`] adds the chordwise legs on the surface. The velocity is the
//! freestream plus everything the lattice and its image induce at the segment midpoint (a
//! segment does not induce on its own line). The wake legs are force-free by assumption.

use super::AeroError;
use super::kernel::line_vortex_2d;
use super::lattice::{BoundSegment, Field, SurfaceLattice, bound_segments, induced_velocity};
use super::lattice::{unknowns, wake_legs};
use super::vec3::Vec3;

/// Which bound segments carry Kutta–Joukowski force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceSegments {
    /// Spanwise bound segments only.
    Spanwise,
    /// Spanwise segments and the chordwise legs on the surface.
    All,
}

/// Total force and moment (per ρ = 1, V = 1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// Force, ground frame, N per (kg/m³ · m²/s²).
    pub force: Vec3,
    /// Moment about the reference point, ground frame.
    pub moment: Vec3,
}

/// Kutta–Joukowski force on one segment in the total local velocity `v` (per ρ = 1).
#[inline]
pub fn kj_force(seg: &BoundSegment, v: Vec3) -> Vec3 {
    v.cross(seg.l) * seg.gamma
}

/// Add one segment's force and moment about `reference` to `acc`.
#[inline]
pub fn add_segment(acc: &mut Forces, seg: &BoundSegment, v: Vec3, reference: Vec3) {
    let f = kj_force(seg, v);
    acc.force += f;
    acc.moment += (seg.mid - reference).cross(f);
}

/// Near-field loads: sum of [`kj_force`] over the force-carrying segments (O(N²); the host
/// crate does the same in parallel). `vinf` is the unit freestream (ground frame).
#[allow(clippy::too_many_arguments)]
pub fn near_field(
    surfaces: &[SurfaceLattice],
    gamma: &[f64],
    vinf: Vec3,
    field: &Field,
    which: ForceSegments,
    reference: Vec3,
    scratch: &mut [f64],
) -> Result<Forces, AeroError> {
    let total = unknowns(surfaces)?;
    if gamma.len() < total {
        return Err(AeroError::BufferTooSmall { needed: total });
    }
    let mut acc = Forces::default();
    let mut err = None;
    for s in surfaces {
        let g = &gamma[s.offset..s.offset + s.layout.rings()];
        bound_segments(
            s,
            g,
            which == ForceSegments::All,
            |seg| match induced_velocity(surfaces, gamma, seg.mid, field, scratch) {
                Ok(v) => add_segment(&mut acc, &seg, vinf + v, reference),
                Err(e) => err = Some(e),
            },
        );
    }
    match err {
        Some(e) => Err(e),
        None => Ok(acc),
    }
}

/// Far-field (Trefftz plane) results, per ρ = 1, V = 1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Trefftz {
    /// Lift (z), from ρ V Γ per strip.
    pub lift: f64,
    /// Side force (y).
    pub side: f64,
    /// Induced drag, ½ ρ Σ Γ (−w_n) Δs with the wake's own (and its image's) normal-wash.
    pub drag: f64,
}

/// Trefftz-plane analysis of the straight wake (legs along +x from the trailing-edge nodes):
/// the normal-wash at each strip's trailing-edge force point (fraction `w`) from every leg as a 2D line vortex,
/// plus the image legs in ground effect.
pub fn trefftz(
    surfaces: &[SurfaceLattice],
    gamma: &[f64],
    field: &Field,
) -> Result<Trefftz, AeroError> {
    let total = unknowns(surfaces)?;
    if gamma.len() < total {
        return Err(AeroError::BufferTooSmall { needed: total });
    }
    let mut out = Trefftz::default();
    for s in surfaces {
        let l = s.layout;
        let g = &gamma[s.offset..s.offset + l.rings()];
        for j in 0..l.n_strips {
            let a = s.nodes[l.node(l.nc, j)];
            let b = s.nodes[l.node(l.nc, j + 1)];
            let (ly, lz) = (b.y - a.y, b.z - a.z);
            let w = s.panels[l.ring(l.nc - 1, j)].w;
            let (my, mz) = (a.y + w * (b.y - a.y), a.z + w * (b.z - a.z));
            let gj = g[l.ring(l.nc - 1, j)];
            let (mut vy, mut vz) = (0.0, 0.0);
            for s2 in surfaces {
                let g2 = &gamma[s2.offset..s2.offset + s2.layout.rings()];
                wake_legs(s2, g2, |y0, z0, gk| {
                    let (uy, uz) = line_vortex_2d(my, mz, y0, z0, field.core);
                    vy += gk * uy;
                    vz += gk * uz;
                    if field.ground {
                        let (uy, uz) = line_vortex_2d(my, mz, y0, -z0, field.core);
                        vy -= gk * uy;
                        vz -= gk * uz;
                    }
                });
            }
            out.lift += gj * ly;
            out.side -= gj * lz;
            out.drag -= 0.5 * gj * (vz * ly - vy * lz);
        }
    }
    Ok(out)
}

/// Unit freestream at angle `delta` (rad) above the ground-frame x axis.
pub fn freestream(delta: f64) -> Vec3 {
    Vec3::new(libm::cos(delta), 0.0, libm::sin(delta))
}

/// Lift (⊥ freestream, up), drag (along freestream) and side force from a ground-frame force
/// and the freestream angle `delta`.
pub fn wind_axes(force: Vec3, delta: f64) -> (f64, f64, f64) {
    let (s, c) = (libm::sin(delta), libm::cos(delta));
    (
        -force.x * s + force.z * c,
        force.x * c + force.z * s,
        force.y,
    )
}
