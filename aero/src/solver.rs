//! Influence-matrix assembly (rayon), the dense LU (faer or the core's plain LU) reused for
//! every right-hand side, mirror symmetry ([`crate::symmetry`]) and the near-field loads.

use std::time::{Duration, Instant};

use faer::MatRef;
use faer::linalg::solvers::PartialPivLu;
use faer::prelude::Solve;
use firmware_core::aero::AeroError;
use firmware_core::aero::geometry::Panel;
use firmware_core::aero::lattice::{self, Field, SCRATCH_PER_NODE, SurfaceLattice};
use firmware_core::aero::loads::{self, ForceSegments, Forces};
use firmware_core::aero::thickness::{self, Source};
use firmware_core::aero::vec3::Vec3;
use rayon::prelude::*;

use crate::symmetry::Symmetry;
use crate::{Error, Lattice};

/// Assemble the influence matrix, row-major n × n (row i: control point i), in parallel.
pub fn assemble(lat: &Lattice, field: &Field) -> Result<Vec<f64>, Error> {
    assemble_with(lat, field, None)
}

/// [`assemble`], reduced by `sym` when given (rows and columns of the reduced unknowns).
pub fn assemble_with(
    lat: &Lattice,
    field: &Field,
    sym: Option<&Symmetry>,
) -> Result<Vec<f64>, Error> {
    let full = lat.unknowns;
    let views = lat.views();
    let all: Vec<Panel> = lat.panels().copied().collect();
    let panels: Vec<Panel> = match sym {
        Some(s) => s.control.iter().map(|&k| all[k]).collect(),
        None => all,
    };
    let n = panels.len();
    let mut a = vec![0.0; n * n];
    let max_nodes = lat.max_nodes();
    let arch = pulp::Arch::new();
    a.par_chunks_mut(n.max(1))
        .zip(panels.par_iter())
        .try_for_each_init(
            || (vec![0.0; SCRATCH_PER_NODE * max_nodes], vec![0.0; full]),
            |(scratch, wide), (row, p)| -> Result<(), AeroError> {
                // The kernel is inlined into the dispatched closure, so it is compiled for the
                // best instruction set found at run time (AVX2/FMA on x86-64).
                let out: &mut [f64] = if sym.is_some() { wide } else { row };
                influence_row_simd(arch, &views, p.cp, p.normal, field, scratch, out)?;
                if let Some(s) = sym {
                    s.fold(wide, row);
                }
                Ok(())
            },
        )?;
    Ok(a)
}

/// Wall-clock split of one solve.
#[derive(Debug, Clone, Copy, Default)]
pub struct Timings {
    /// Lattice build and influence-matrix assembly.
    pub assembly: Duration,
    /// LU factorisation.
    pub factorisation: Duration,
    /// Right-hand sides and back-substitutions.
    pub solves: Duration,
    /// Near-field and Trefftz loads.
    pub loads: Duration,
}

/// Which dense LU factorises the influence matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LuBackend {
    /// faer's blocked, SIMD, multi-threaded partial-pivoting LU.
    Faer,
    /// The plain row-pivoting LU of `firmware_core::aero::solve` (the benchmark baseline).
    Plain,
    /// Plain below [`AUTO_PLAIN_BELOW`] unknowns (where blocking does not pay, and which keeps
    /// unoptimised test builds fast), faer above.
    Auto,
}

/// Size below which [`LuBackend::Auto`] uses the plain LU.
pub const AUTO_PLAIN_BELOW: usize = 400;

enum Factors {
    Faer(PartialPivLu<f64>),
    Plain { lu: Vec<f64>, piv: Vec<usize> },
}

/// A factorised lattice: one LU per geometry and height, reused for every right-hand side.
pub struct Solver {
    /// The lattice.
    pub lattice: Lattice,
    /// Ground image and core.
    pub field: Field,
    lu: Factors,
    /// Mirror symmetry used (None: the full lattice was solved).
    pub symmetry: Option<Symmetry>,
    /// Include the ground image of the thickness sources (in ground effect only).
    pub thickness: bool,
    /// Time spent building it.
    pub timings: Timings,
}

impl Solver {
    /// Assemble and factorise; `symmetric` uses the mirror symmetry when the lattice has it.
    pub fn new(
        lattice: Lattice,
        field: Field,
        backend: LuBackend,
        symmetric: bool,
    ) -> Result<Solver, Error> {
        let t0 = Instant::now();
        let symmetry = if symmetric {
            Symmetry::detect(&lattice)
        } else {
            None
        };
        let mut a = assemble_with(&lattice, &field, symmetry.as_ref())?;
        let t1 = Instant::now();
        let n = symmetry
            .as_ref()
            .map_or(lattice.unknowns, Symmetry::unknowns);
        let plain = match backend {
            LuBackend::Faer => false,
            LuBackend::Plain => true,
            LuBackend::Auto => n < AUTO_PLAIN_BELOW,
        };
        let lu = if plain {
            let mut piv = vec![0; n];
            firmware_core::aero::solve::lu_factor(&mut a, n, &mut piv)?;
            Factors::Plain { lu: a, piv }
        } else {
            // `a` is row-major A, i.e. column-major Aᵀ: factorise Aᵀ and solve with its
            // transpose (no copy into column order).
            Factors::Faer(MatRef::from_column_major_slice(&a, n, n).partial_piv_lu())
        };
        let t2 = Instant::now();
        Ok(Solver {
            lattice,
            field,
            lu,
            symmetry,
            thickness: true,
            timings: Timings {
                assembly: t1 - t0,
                factorisation: t2 - t1,
                ..Timings::default()
            },
        })
    }

    /// Ring strengths (every ring of the lattice) for the unit freestreams at angles `deltas`
    /// (rad above ground-frame x): all right-hand sides in one blocked triangular solve.
    pub fn solve(&self, deltas: &[f64]) -> Vec<Vec<f64>> {
        let all: Vec<&Panel> = self.lattice.panels().collect();
        let panels: Vec<&Panel> = match &self.symmetry {
            Some(s) => s.control.iter().map(|&k| all[k]).collect(),
            None => all,
        };
        let n = panels.len();
        let src = self.sources();
        // Thickness images: the same for every right-hand side (the sources scale with V).
        let arch = pulp::Arch::new();
        let ws: Vec<Vec3> = panels
            .par_iter()
            .map(|p| image_velocity_simd(arch, src, p.cp))
            .collect();
        let rhs = |d: f64| -> Vec<f64> {
            let v = loads::freestream(d);
            panels
                .iter()
                .zip(&ws)
                .map(|(p, w)| -(v + *w).dot(p.normal))
                .collect()
        };
        let reduced: Vec<Vec<f64>> = match &self.lu {
            Factors::Faer(lu) => {
                let mut m = faer::Mat::<f64>::from_fn(n, deltas.len(), |i, j| {
                    -(loads::freestream(deltas[j]) + ws[i]).dot(panels[i].normal)
                });
                lu.solve_transpose_in_place(m.as_mut());
                (0..deltas.len())
                    .map(|j| (0..n).map(|i| m[(i, j)]).collect())
                    .collect()
            }
            Factors::Plain { lu, piv } => deltas
                .iter()
                .map(|&d| {
                    let mut b = rhs(d);
                    // Sizes match by construction; an error cannot occur here.
                    let _ = firmware_core::aero::solve::lu_solve(lu, n, piv, &mut b);
                    b
                })
                .collect(),
        };
        match &self.symmetry {
            Some(s) => reduced.iter().map(|g| s.expand(g)).collect(),
            None => reduced,
        }
    }
}

impl Solver {
    /// The thickness sources whose ground images act on this lattice (empty out of ground
    /// effect or with `thickness` off).
    pub fn sources(&self) -> &[Source] {
        if self.thickness && self.field.ground {
            &self.lattice.sources
        } else {
            &[]
        }
    }
}

/// Near-field loads of a solved lattice in parallel (same per-segment formula as the core's
/// `near_field`). The thickness sources act through the ring strengths only (linear thin-wing
/// theory, [`firmware_core::aero::thickness`]): their velocity is not in the Kutta–Joukowski
/// force, whose product with it is second order and, without the matching Lagally force on
/// the sources, would give a spurious drag or thrust. With mirror symmetry, only the port half's force points are evaluated and weighted
/// ([`Symmetry::weight`]); the side force and the rolling and yawing moments are then zero
/// (the reference point must lie on the plane y = 0).
pub fn near_field(
    solver: &Solver,
    gamma: &[f64],
    vinf: Vec3,
    which: ForceSegments,
    reference: Vec3,
) -> Result<Forces, Error> {
    let (lat, field) = (&solver.lattice, &solver.field);
    let sym = solver.symmetry.as_ref();
    let views = lat.views();
    let tol = 1e-9
        * lat
            .surfaces
            .iter()
            .map(|s| s.nodes.iter().fold(0.0_f64, |m, p| m.max(p.y.abs())))
            .fold(0.0, f64::max);
    let mut segs = Vec::new();
    for s in &views {
        let g = &gamma[s.offset..s.offset + s.layout.rings()];
        lattice::bound_segments(s, g, which == ForceSegments::All, |b| {
            let w = match sym {
                Some(_) => Symmetry::weight(b.mid.y, tol),
                None => 1.0,
            };
            if b.gamma != 0.0 && w != 0.0 {
                segs.push((b, w))
            }
        });
    }
    let max_nodes = lat.max_nodes();
    let arch = pulp::Arch::new();
    let parts: Vec<Forces> = segs
        .par_chunks(64)
        .map_init(
            || vec![0.0; SCRATCH_PER_NODE * max_nodes],
            |scratch, chunk| {
                let mut acc = Forces::default();
                for (b, w) in chunk {
                    let v = induced_velocity_simd(arch, &views, gamma, b.mid, field, scratch)?;
                    let mut one = Forces::default();
                    loads::add_segment(&mut one, b, vinf + v, reference);
                    acc.force += one.force * *w;
                    acc.moment += one.moment * *w;
                }
                Ok::<Forces, AeroError>(acc)
            },
        )
        .collect::<Result<_, _>>()?;
    let mut total = Forces::default();
    for p in parts {
        total.force += p.force;
        total.moment += p.moment;
    }
    if sym.is_some() {
        total.force.y = 0.0;
        total.moment.x = 0.0;
        total.moment.z = 0.0;
    }
    Ok(total)
}

/// One influence row as a pulp operation: `with_simd` is monomorphised for, and inlined into,
/// the instruction set pulp detects at run time (AVX2 + FMA on x86-64), so the core's
/// kernel loops (all `#[inline(always)]`) are compiled for it.
struct RowOp<'a, 'b> {
    views: &'a [SurfaceLattice<'b>],
    p: Vec3,
    n: Vec3,
    field: &'a Field,
    scratch: &'a mut [f64],
    row: &'a mut [f64],
}

impl pulp::WithSimd for RowOp<'_, '_> {
    type Output = Result<(), AeroError>;
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        lattice::influence_row(
            self.views,
            self.p,
            self.n,
            self.field,
            self.scratch,
            self.row,
        )
    }
}

/// Induced velocity at one point as a pulp operation (see [`RowOp`]).
struct VelocityOp<'a, 'b> {
    views: &'a [SurfaceLattice<'b>],
    gamma: &'a [f64],
    p: Vec3,
    field: &'a Field,
    scratch: &'a mut [f64],
}

impl pulp::WithSimd for VelocityOp<'_, '_> {
    type Output = Result<Vec3, AeroError>;
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        lattice::induced_velocity(self.views, self.gamma, self.p, self.field, self.scratch)
    }
}

/// Velocity of the thickness-source images at one point as a pulp operation.
struct ImageOp<'a> {
    sources: &'a [Source],
    p: Vec3,
}

impl pulp::WithSimd for ImageOp<'_> {
    type Output = Vec3;
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        thickness::image_velocity(self.sources, self.p)
    }
}

/// [`thickness::image_velocity`] through the run-time detected instruction set.
pub fn image_velocity_simd(arch: pulp::Arch, sources: &[Source], p: Vec3) -> Vec3 {
    if sources.is_empty() {
        return Vec3::ZERO;
    }
    arch.dispatch(ImageOp { sources, p })
}

/// [`lattice::influence_row`] through the run-time detected instruction set.
pub fn influence_row_simd(
    arch: pulp::Arch,
    views: &[SurfaceLattice],
    p: Vec3,
    n: Vec3,
    field: &Field,
    scratch: &mut [f64],
    row: &mut [f64],
) -> Result<(), AeroError> {
    arch.dispatch(RowOp {
        views,
        p,
        n,
        field,
        scratch,
        row,
    })
}

/// [`lattice::induced_velocity`] through the run-time detected instruction set.
pub fn induced_velocity_simd(
    arch: pulp::Arch,
    views: &[SurfaceLattice],
    gamma: &[f64],
    p: Vec3,
    field: &Field,
    scratch: &mut [f64],
) -> Result<Vec3, AeroError> {
    arch.dispatch(VelocityOp {
        views,
        gamma,
        p,
        field,
        scratch,
    })
}
