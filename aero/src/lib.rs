//! Host-side vortex-lattice solver of wigbench (issue 5, equations.md §3).
//!
//! The physics (geometry, NACA mean line, Biot–Savart kernel, ground images, loads, skin
//! friction, the thesis's σ factors) lives in [`firmware_core::aero`]; this crate only does
//! what needs a heap and threads: it builds lattices into `Vec`s ([`Lattice`]), assembles the
//! influence matrix in parallel (rayon, one row per control point through
//! [`firmware_core::aero::lattice::influence_row`]), factorises it once with faer's blocked
//! partial-pivoting LU ([`Solver`]) and reuses the factors for every right-hand side, sums the
//! near-field loads in parallel, and runs sweeps, derivatives and the validation against the
//! shipped experiments.
//!
//! Units: SI inside (m, rad); angles in degrees only at the edges (`alpha_deg`), converted with
//! `firmware_core::units`. Coefficients on the wing's planform area and mean aerodynamic chord.

pub mod case;
pub mod config;
pub mod validate;

use std::time::{Duration, Instant};

use faer::MatRef;
use faer::linalg::solvers::PartialPivLu;
use faer::prelude::Solve;
use firmware_core::aero::AeroError;
use firmware_core::aero::geometry::{self, Attitude, GridSpec, Layout, Panel, SurfaceSpec};
use firmware_core::aero::lattice::{self, Field, NodeR, SurfaceLattice};
use firmware_core::aero::loads::{self, ForceSegments, Forces};
use firmware_core::aero::vec3::Vec3;
use rayon::prelude::*;

pub use case::{Aircraft, CaseResult, Derivatives, Method};

/// Errors of the host aero crate.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// From the aero core (geometry, buffers, singular matrix).
    #[error("{0}")]
    Aero(#[from] AeroError),
    /// A reference CSV could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// File.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
    /// A reference CSV has a bad line.
    #[error("{path}:{line}: {message}")]
    Csv {
        /// File.
        path: String,
        /// 1-based line number.
        line: usize,
        /// What was expected.
        message: String,
    },
    /// A configuration value is invalid.
    #[error("{0}")]
    Config(String),
}

/// One surface's lattice in owned buffers.
#[derive(Debug, Clone)]
pub struct SurfaceMesh {
    /// Index arithmetic.
    pub layout: Layout,
    /// Nodes (ground frame).
    pub nodes: Vec<Vec3>,
    /// Control points and normals.
    pub panels: Vec<Panel>,
    /// First unknown.
    pub offset: usize,
}

/// The lattices of all surfaces of a configuration at one attitude.
#[derive(Debug, Clone)]
pub struct Lattice {
    /// Surfaces (wing first).
    pub surfaces: Vec<SurfaceMesh>,
    /// Total unknowns (rings).
    pub unknowns: usize,
    /// The attitude it was built at.
    pub attitude: Attitude,
}

impl Lattice {
    /// Build every surface at the attitude.
    pub fn build(parts: &[(SurfaceSpec, GridSpec)], att: &Attitude) -> Result<Lattice, Error> {
        let mut surfaces = Vec::with_capacity(parts.len());
        let mut offset = 0;
        for (spec, grid) in parts {
            let lay = geometry::layout(spec, grid)?;
            let mut nodes = vec![Vec3::ZERO; lay.nodes()];
            let mut panels = vec![Panel::default(); lay.rings()];
            geometry::build(spec, grid, att, &mut nodes, &mut panels)?;
            surfaces.push(SurfaceMesh {
                layout: lay,
                nodes,
                panels,
                offset,
            });
            offset += lay.rings();
        }
        Ok(Lattice {
            surfaces,
            unknowns: offset,
            attitude: *att,
        })
    }

    /// Borrowed views for the core's functions.
    pub fn views(&self) -> Vec<SurfaceLattice<'_>> {
        self.surfaces
            .iter()
            .map(|s| SurfaceLattice {
                layout: s.layout,
                nodes: &s.nodes,
                panels: &s.panels,
                offset: s.offset,
            })
            .collect()
    }

    fn max_nodes(&self) -> usize {
        self.surfaces
            .iter()
            .map(|s| s.layout.nodes())
            .max()
            .unwrap_or(0)
    }

    /// All control panels in unknown order.
    pub fn panels(&self) -> impl Iterator<Item = &Panel> {
        self.surfaces.iter().flat_map(|s| s.panels.iter())
    }
}

/// Assemble the influence matrix, row-major n × n (row i: control point i), in parallel.
pub fn assemble(lat: &Lattice, field: &Field) -> Result<Vec<f64>, Error> {
    let n = lat.unknowns;
    let views = lat.views();
    let panels: Vec<Panel> = lat.panels().copied().collect();
    let mut a = vec![0.0; n * n];
    let max_nodes = lat.max_nodes();
    a.par_chunks_mut(n.max(1))
        .zip(panels.par_iter())
        .try_for_each_init(
            || vec![NodeR::default(); max_nodes],
            |scratch, (row, p)| lattice::influence_row(&views, p.cp, p.normal, field, scratch, row),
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

/// A factorised lattice: one LU per geometry and height, reused for every right-hand side.
pub struct Solver {
    /// The lattice.
    pub lattice: Lattice,
    /// Ground image and core.
    pub field: Field,
    lu: PartialPivLu<f64>,
    /// Time spent building it.
    pub timings: Timings,
}

impl Solver {
    /// Assemble and factorise.
    pub fn new(lattice: Lattice, field: Field) -> Result<Solver, Error> {
        let t0 = Instant::now();
        let a = assemble(&lattice, &field)?;
        let t1 = Instant::now();
        let n = lattice.unknowns;
        // `a` is row-major A, i.e. column-major Aᵀ: factorise Aᵀ and solve with its transpose
        // (no copy into column order).
        let lu = MatRef::from_column_major_slice(&a, n, n).partial_piv_lu();
        let t2 = Instant::now();
        Ok(Solver {
            lattice,
            field,
            lu,
            timings: Timings {
                assembly: t1 - t0,
                factorisation: t2 - t1,
                ..Timings::default()
            },
        })
    }

    /// Ring strengths for the unit freestreams at angles `deltas` (rad above ground-frame x):
    /// all right-hand sides in one blocked triangular solve.
    pub fn solve(&self, deltas: &[f64]) -> Vec<Vec<f64>> {
        let n = self.lattice.unknowns;
        let panels: Vec<&Panel> = self.lattice.panels().collect();
        let mut rhs = faer::Mat::<f64>::from_fn(n, deltas.len(), |i, j| {
            -loads::freestream(deltas[j]).dot(panels[i].normal)
        });
        self.lu.solve_transpose_in_place(rhs.as_mut());
        (0..deltas.len())
            .map(|j| (0..n).map(|i| rhs[(i, j)]).collect())
            .collect()
    }
}

/// Near-field loads in parallel (same per-segment formula as the core's `near_field`).
pub fn near_field(
    lat: &Lattice,
    gamma: &[f64],
    vinf: Vec3,
    field: &Field,
    which: ForceSegments,
    reference: Vec3,
) -> Result<Forces, Error> {
    let views = lat.views();
    let mut segs = Vec::new();
    for s in &views {
        let g = &gamma[s.offset..s.offset + s.layout.rings()];
        lattice::bound_segments(s, g, which == ForceSegments::All, |b| {
            if b.gamma != 0.0 {
                segs.push(b)
            }
        });
    }
    let max_nodes = lat.max_nodes();
    let parts: Vec<Forces> = segs
        .par_chunks(64)
        .map_init(
            || vec![NodeR::default(); max_nodes],
            |scratch, chunk| {
                let mut acc = Forces::default();
                for b in chunk {
                    let v = lattice::induced_velocity(&views, gamma, b.mid, field, scratch)?;
                    loads::add_segment(&mut acc, b, vinf + v, reference);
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
    Ok(total)
}
