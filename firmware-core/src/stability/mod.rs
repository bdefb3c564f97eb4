//! Longitudinal stability core (no_std, fixed-size storage, degree up to 10).
//!
//! * [`poly`]: real polynomials in `s`, text parser with byte offsets in its errors.
//! * [`roots`]: Aberth–Ehrlich root finder with the "on the axis" tolerance.
//! * [`routh`]: Routh–Hurwitz table with the ε and zero-row special cases, cross-checked
//!   against the roots.
//!
//! Sources: `docs/reference/equations.md` §4 (thesis §4.2–4.3, Tables 6.41–6.51); textbook
//! cases from N. S. Nise, *Control Systems Engineering*, §6.3 (Examples 6.2–6.4).
//! Units: SI (rad, s, rad/s). No panics on input; capacity problems come back as values.

pub mod complex;
pub mod poly;
pub mod roots;

pub use complex::Complex;
pub use poly::{MAX_DEGREE, ParseError, ParseErrorKind, Poly, PolyError};
pub use roots::{Half, RootError, Roots, roots};
pub mod routh;
pub use routh::{Routh, RouthError, SpecialCase};
