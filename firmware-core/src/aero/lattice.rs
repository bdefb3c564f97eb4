//! Influence coefficients and induced velocities of vortex-ring lattices, with the ground as
//! an image lattice.
//!
//! Every segment of a lattice is evaluated once per field point: spanwise segment S(i, j) from
//! node (i, j) to node (i, j+1), chordwise segment C(i, k) from node (i, k) to node (i+1, k), and
//! the semi-infinite wake leg W(k) from trailing-edge node (nc, k) along +x. Ring (i, j) is
//! S(i, j) + C(i, j+1) − S(i+1, j) − C(i, j) (the aft segment absent on the last row, which has
//! W(j+1) − W(j) instead), so a segment's influence is added to the rings that share it.
//!
//! Ground: the plane z = 0 of the ground frame. Its image lattice (z → −z, circulation reversed)
//! induces at p the mirror of what the real lattice induces at the mirrored point p'; so the
//! image needs no second copy of the geometry, and adds no unknowns. Units: unit circulation,
//! velocities in m/s per (m²/s). No allocation; `scratch` holds one entry per node.

use super::AeroError;
use super::geometry::{Layout, Panel};
use super::kernel::{segment_pre, semi_infinite_pre};
use super::vec3::Vec3;

/// Direction of the wake legs (ground frame: the freestream).
pub const WAKE_DIR: Vec3 = Vec3::new(1.0, 0.0, 0.0);

/// One surface's lattice, with the index of its first unknown in the global system.
#[derive(Debug, Clone, Copy)]
pub struct SurfaceLattice<'a> {
    /// Index arithmetic.
    pub layout: Layout,
    /// Nodes, ground frame, m.
    pub nodes: &'a [Vec3],
    /// Control points and normals, ground frame.
    pub panels: &'a [Panel],
    /// Index of ring (0, 0) in the global unknown vector.
    pub offset: usize,
}

/// Settings shared by all evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Image lattice about z = 0 (in ground effect) or not.
    pub ground: bool,
    /// Core cut-off radius, m.
    pub core: f64,
}

/// Per-node scratch: r = p − node and 1/|r|.
#[derive(Debug, Clone, Copy, Default)]
pub struct NodeR {
    r: Vec3,
    inv: f64,
}

fn prepare(s: &SurfaceLattice, p: Vec3, scratch: &mut [NodeR]) -> Result<(), AeroError> {
    let n = s.layout.nodes();
    if scratch.len() < n || s.nodes.len() < n {
        return Err(AeroError::BufferTooSmall { needed: n });
    }
    for (q, node) in scratch[..n].iter_mut().zip(&s.nodes[..n]) {
        let r = p - *node;
        *q = NodeR {
            r,
            inv: 1.0 / libm::sqrt(r.norm2() + 1e-300),
        };
    }
    Ok(())
}

/// Normal-wash of every segment of one prepared surface, added to the rings sharing it
/// (`row` is this surface's slice of the influence row). Ring (i, j) collects
/// S(i, j) − S(i+1, j) + C(i, j+1) − C(i, j), the last row W(j+1) − W(j) instead of the aft
/// segment. Loops run over contiguous node lines (node(i, k) = k (nc + 1) + i) without
/// per-segment dispatch.
fn scatter_wash(l: &Layout, sc: &[NodeR], n: Vec3, core: f64, row: &mut [f64]) {
    let (nc, ns) = (l.nc, l.n_strips);
    let line = |k: usize| &sc[k * (nc + 1)..(k + 1) * (nc + 1)];
    for k in 0..=ns {
        let a = line(k);
        // Chordwise C(i, k): + to ring (i, k − 1), − to ring (i, k).
        for i in 0..nc {
            let (p, q) = (a[i], a[i + 1]);
            let w = segment_pre(p.r, p.inv, q.r, q.inv, core).dot(n);
            if k > 0 {
                row[(k - 1) * nc + i] += w;
            }
            if k < ns {
                row[k * nc + i] -= w;
            }
        }
        // Wake W(k): like a chordwise segment on the last ring row.
        let t = a[nc];
        let w = semi_infinite_pre(t.r, t.inv, WAKE_DIR, core).dot(n);
        if k > 0 {
            row[(k - 1) * nc + nc - 1] += w;
        }
        if k < ns {
            row[k * nc + nc - 1] -= w;
            // Spanwise S(i, k): + to ring (i, k), − to ring (i − 1, k).
            let b = line(k + 1);
            let r = &mut row[k * nc..(k + 1) * nc];
            for i in 0..nc {
                let (p, q) = (a[i], b[i]);
                let w = segment_pre(p.r, p.inv, q.r, q.inv, core).dot(n);
                r[i] += w;
                if i > 0 {
                    r[i - 1] -= w;
                }
            }
        }
    }
}

/// Velocity of one prepared surface with ring strengths `g` (the bookkeeping of
/// [`scatter_wash`] transposed: each segment's net circulation times its velocity).
fn gather_velocity(l: &Layout, sc: &[NodeR], g: &[f64], core: f64) -> Vec3 {
    let (nc, ns) = (l.nc, l.n_strips);
    let line = |k: usize| &sc[k * (nc + 1)..(k + 1) * (nc + 1)];
    let ring = |i: usize, j: usize| g[j * nc + i];
    let mut v = Vec3::ZERO;
    for k in 0..=ns {
        let a = line(k);
        for i in 0..nc {
            let left = if k > 0 { ring(i, k - 1) } else { 0.0 };
            let right = if k < ns { ring(i, k) } else { 0.0 };
            let (p, q) = (a[i], a[i + 1]);
            v += segment_pre(p.r, p.inv, q.r, q.inv, core) * (left - right);
        }
        let left = if k > 0 { ring(nc - 1, k - 1) } else { 0.0 };
        let right = if k < ns { ring(nc - 1, k) } else { 0.0 };
        let t = a[nc];
        v += semi_infinite_pre(t.r, t.inv, WAKE_DIR, core) * (left - right);
        if k < ns {
            let b = line(k + 1);
            for i in 0..nc {
                let gi = ring(i, k) - if i > 0 { ring(i - 1, k) } else { 0.0 };
                let (p, q) = (a[i], b[i]);
                v += segment_pre(p.r, p.inv, q.r, q.inv, core) * gi;
            }
        }
    }
    v
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Seg {
    Span,
    Chord,
    Wake,
}

/// Net circulation of segment (kind, i, k) for ring strengths `g` of one surface.
#[inline]
fn strength(l: &Layout, kind: Seg, i: usize, k: usize, g: &[f64]) -> f64 {
    match kind {
        Seg::Span => g[l.ring(i, k)] - if i > 0 { g[l.ring(i - 1, k)] } else { 0.0 },
        Seg::Chord | Seg::Wake => {
            let i = if kind == Seg::Wake { l.nc - 1 } else { i };
            let left = if k > 0 { g[l.ring(i, k - 1)] } else { 0.0 };
            let right = if k < l.n_strips { g[l.ring(i, k)] } else { 0.0 };
            left - right
        }
    }
}

/// Total number of unknowns of a set of surfaces (checks the offsets are contiguous).
pub fn unknowns(surfaces: &[SurfaceLattice]) -> Result<usize, AeroError> {
    let mut n = 0;
    for s in surfaces {
        if s.offset != n || s.panels.len() < s.layout.rings() {
            return Err(AeroError::Geometry("surface offsets must be contiguous"));
        }
        n += s.layout.rings();
    }
    Ok(n)
}

/// One row of the influence matrix: `row[k]` = normal velocity at `p` along `n` induced by
/// unit ring k (real lattice plus, in ground effect, its image). `row` is overwritten.
pub fn influence_row(
    surfaces: &[SurfaceLattice],
    p: Vec3,
    n: Vec3,
    field: &Field,
    scratch: &mut [NodeR],
    row: &mut [f64],
) -> Result<(), AeroError> {
    let total = unknowns(surfaces)?;
    if row.len() < total {
        return Err(AeroError::BufferTooSmall { needed: total });
    }
    row[..total].fill(0.0);
    let images = if field.ground { 2 } else { 1 };
    for img in 0..images {
        let (pp, nn) = if img == 0 {
            (p, n)
        } else {
            (p.mirror_z(), n.mirror_z())
        };
        for s in surfaces {
            prepare(s, pp, scratch)?;
            let l = s.layout;
            scatter_wash(
                &l,
                scratch,
                nn,
                field.core,
                &mut row[s.offset..s.offset + l.rings()],
            );
        }
    }
    Ok(())
}

/// Velocity at `p` induced by all surfaces with ring strengths `gamma` (global vector), plus
/// their images in ground effect (freestream not included).
pub fn induced_velocity(
    surfaces: &[SurfaceLattice],
    gamma: &[f64],
    p: Vec3,
    field: &Field,
    scratch: &mut [NodeR],
) -> Result<Vec3, AeroError> {
    let total = unknowns(surfaces)?;
    if gamma.len() < total {
        return Err(AeroError::BufferTooSmall { needed: total });
    }
    let mut v = Vec3::ZERO;
    let images = if field.ground { 2 } else { 1 };
    for img in 0..images {
        let pp = if img == 0 { p } else { p.mirror_z() };
        let mut vi = Vec3::ZERO;
        for s in surfaces {
            prepare(s, pp, scratch)?;
            let l = s.layout;
            let g = &gamma[s.offset..s.offset + l.rings()];
            vi += gather_velocity(&l, scratch, g, field.core);
        }
        v += if img == 0 { vi } else { vi.mirror_z() };
    }
    Ok(v)
}

/// A bound segment that carries force: force point, vector (m), net circulation and strip.
/// The force point of a spanwise segment is at the strip's control-point fraction `w` (the
/// cosine-angle midpoint with cosine spacing, equations.md §3); of a chordwise one, its middle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundSegment {
    /// Force point, ground frame, m.
    pub mid: Vec3,
    /// Segment vector (start → end), m.
    pub l: Vec3,
    /// Net circulation, m²/s (per unit freestream speed).
    pub gamma: f64,
    /// Strip it belongs to (chordwise segments: the strip to their port side, or 0).
    pub strip: usize,
    /// True for spanwise (bound-vortex) segments, false for the chordwise legs on the surface.
    pub spanwise: bool,
}

/// Visit the segments of one surface that carry Kutta–Joukowski force: all spanwise segments
/// and, if `chordwise`, the chordwise legs on the surface (the semi-infinite wake legs are
/// force-free by assumption). `g` are this surface's ring strengths.
pub fn bound_segments(
    s: &SurfaceLattice,
    g: &[f64],
    chordwise: bool,
    mut f: impl FnMut(BoundSegment),
) {
    let l = s.layout;
    if g.len() < l.rings() || s.nodes.len() < l.nodes() || s.panels.len() < l.rings() {
        return;
    }
    for k in 0..=l.n_strips {
        for i in 0..l.nc {
            let a = s.nodes[l.node(i, k)];
            if k < l.n_strips {
                let b = s.nodes[l.node(i, k + 1)];
                f(BoundSegment {
                    mid: a.lerp(b, s.panels[l.ring(i, k)].w),
                    l: b - a,
                    gamma: strength(&l, Seg::Span, i, k, g),
                    strip: k,
                    spanwise: true,
                });
            }
            if chordwise {
                let b = s.nodes[l.node(i + 1, k)];
                f(BoundSegment {
                    mid: a.lerp(b, 0.5),
                    l: b - a,
                    gamma: strength(&l, Seg::Chord, i, k, g),
                    strip: k.saturating_sub(1).min(l.n_strips - 1),
                    spanwise: false,
                });
            }
        }
    }
}

/// Trailing vortices in the Trefftz plane: visit `(y, z, Γ)` of every wake leg of one surface
/// (Γ about +x).
pub fn wake_legs(s: &SurfaceLattice, g: &[f64], mut f: impl FnMut(f64, f64, f64)) {
    let l = s.layout;
    if g.len() < l.rings() || s.nodes.len() < l.nodes() {
        return;
    }
    for k in 0..=l.n_strips {
        let t = s.nodes[l.node(l.nc, k)];
        f(t.y, t.z, strength(&l, Seg::Wake, 0, k, g));
    }
}
