//! Routh–Hurwitz table with its special cases, cross-checked against the roots.
//!
//! Rule (equations.md §4; Nise, *Control Systems Engineering*, §6.2–6.4): the number of sign
//! changes in the first column equals the number of right-half-plane (RHP) roots.
//!
//! Special cases, each recorded in [`Routh::special_cases`]:
//! * **roots at the origin**: trailing zero coefficients are factored out first (`s^k`); they
//!   are jω roots (repeated when `k ≥ 2`).
//! * **zero first element** (row not all zero): replaced by `ε·max|row|` and the table is
//!   finished; this is repeated for ε = 1e-3, 1e-6, 1e-9 and the first-column sign pattern of
//!   the last two must agree (the limit ε → 0⁺). The ε method can hide jω roots (the zero row
//!   they would cause is perturbed away), so whenever ε was needed the factor
//!   `g = gcd(even part, odd part)` (the roots that come in pairs `z, −z`, jω roots among
//!   them) is split off and counted by its own table (a zero row at once) and that of `p/g`;
//!   and the counts are cross-checked against the roots.
//! * **zero row** at `s^k`: the row above is the auxiliary polynomial `A(s)` (a factor of the
//!   characteristic polynomial, roots symmetric about the origin); its derivative replaces the
//!   zero row. Sign changes from the auxiliary row down are RHP roots of `A`, so
//!   `deg A − 2·(those sign changes)` roots of `A` lie on the jω axis. A further zero row below
//!   the first means `A` has repeated roots; jω roots found by that second auxiliary
//!   polynomial are repeated jω roots (unstable: the response grows like `t·sin ωt`).
//!
//! An element counts as zero when the cross-product that produced it cancels to within
//! [`ZERO_TOL`] of its terms. `stable` is true only with no RHP and no jω roots, by both the
//! table and the roots. No panics; capacity is fixed by [`MAX_DEGREE`].

use heapless::Vec;

use super::poly::{MAX_DEGREE, Poly};
use super::roots::{RootError, Roots, roots};

/// Columns of the table (`MAX_DEGREE / 2 + 1`).
pub const MAX_COLS: usize = MAX_DEGREE / 2 + 1;
/// Relative cancellation under which a computed element is taken as exactly zero.
pub const ZERO_TOL: f64 = 1e-10;
/// The ε values tried, relative to the largest entry of the row (limit ε → 0⁺).
pub const EPSILONS: [f64; 3] = [1e-3, 1e-6, 1e-9];
/// Relative tolerance of the Euclid remainders in `gcd(even part, odd part)`.
pub const GCD_TOL: f64 = 1e-9;

/// A special case met while building the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpecialCase {
    /// `s^count` was factored out (roots at the origin).
    OriginRoots {
        /// Number of roots at `s = 0`.
        count: usize,
    },
    /// The first element of row `s^power` was zero and replaced by ε.
    ZeroFirstElement {
        /// Power of the row.
        power: usize,
    },
    /// Row `s^power` was all zero; `aux` (from the row above) was differentiated into it.
    ZeroRow {
        /// Power of the zero row.
        power: usize,
        /// The auxiliary polynomial (row `s^(power+1)`).
        aux: Poly,
        /// Roots of `aux` on the jω axis (with multiplicity), from the sign changes.
        jw_roots: usize,
    },
    /// The table's counts differ from the roots' counts.
    RootsDisagree {
        /// RHP roots according to the root finder.
        rhp_from_roots: usize,
        /// jω-axis roots according to the root finder.
        jw_from_roots: usize,
    },
    /// The ε sign pattern changed between the two smallest ε (limit not reached).
    EpsilonInconclusive,
    /// The ε method was needed and the polynomial has a factor `g(s)` whose roots come in
    /// pairs `z, −z` (jω roots among them), `g = gcd(even part, odd part)`. The ε table can
    /// hide such roots, so the counts come from the tables of `g` and of `p/g` instead.
    SymmetricFactor {
        /// The factor (even polynomial).
        factor: Poly,
        /// RHP roots of the factor.
        rhp_roots: usize,
        /// jω roots of the factor (with multiplicity).
        jw_roots: usize,
    },
}

impl SpecialCase {
    /// Short machine-readable name.
    pub fn name(&self) -> &'static str {
        match self {
            SpecialCase::OriginRoots { .. } => "origin_roots",
            SpecialCase::ZeroFirstElement { .. } => "zero_first_element",
            SpecialCase::ZeroRow { .. } => "zero_row",
            SpecialCase::RootsDisagree { .. } => "roots_disagree",
            SpecialCase::EpsilonInconclusive => "epsilon_inconclusive",
            SpecialCase::SymmetricFactor { .. } => "symmetric_factor",
        }
    }
}

/// Why no table could be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RouthError {
    /// The root finder (cross-check) failed.
    Roots(RootError),
    /// More special cases than the fixed list holds (cannot happen below degree 10).
    TooManySpecialCases,
}

impl core::fmt::Display for RouthError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RouthError::Roots(e) => write!(f, "{e}"),
            RouthError::TooManySpecialCases => f.write_str("too many special cases"),
        }
    }
}

/// A finished Routh table and its verdict.
#[derive(Debug, Clone)]
pub struct Routh {
    poly: Poly,
    rows: [[f64; MAX_COLS]; MAX_DEGREE + 1],
    n_rows: usize,
    epsilon: Option<f64>,
    special: Vec<SpecialCase, 16>,
    sign_changes: usize,
    rhp_table: usize,
    jw_table: usize,
    repeated_jw: bool,
    roots: Roots,
    rhp_from_roots: usize,
    jw_from_roots: usize,
}

/// One pass over the table with a given relative ε.
struct Pass {
    rows: [[f64; MAX_COLS]; MAX_DEGREE + 1],
    n_rows: usize,
    used_eps: bool,
    zero_first: Vec<usize, { MAX_DEGREE + 1 }>,
    /// (row index, aux) for each zero row.
    zero_rows: Vec<(usize, Poly), { MAX_DEGREE + 1 }>,
}

fn is_cancelled(ad: f64, bc: f64) -> bool {
    libm::fabs(ad - bc) <= ZERO_TOL * (libm::fabs(ad) + libm::fabs(bc))
}

fn build(q: &Poly, eps: f64) -> Pass {
    let n = q.degree();
    let mut p = Pass {
        rows: [[0.0; MAX_COLS]; MAX_DEGREE + 1],
        n_rows: n + 1,
        used_eps: false,
        zero_first: Vec::new(),
        zero_rows: Vec::new(),
    };
    let c = q.coeffs();
    for (i, &a) in c.iter().enumerate() {
        p.rows[i % 2][i / 2] = a;
    }
    for r in 1..=n {
        if r >= 2 {
            let a = p.rows[r - 1][0];
            for j in 0..MAX_COLS - 1 {
                let ad = a * p.rows[r - 2][j + 1];
                let bc = p.rows[r - 2][0] * p.rows[r - 1][j + 1];
                p.rows[r][j] = if is_cancelled(ad, bc) {
                    0.0
                } else {
                    (ad - bc) / a
                };
            }
        }
        let power = n - r;
        if p.rows[r].iter().all(|&v| v == 0.0) {
            // Zero row: the auxiliary polynomial is the row above (power + 1, even steps).
            let ap = power + 1;
            let mut asc = [0.0; MAX_DEGREE + 1];
            for j in 0..=ap / 2 {
                asc[ap - 2 * j] = p.rows[r - 1][j];
            }
            if let Ok(aux) = Poly::from_ascending(&asc[..=ap]) {
                let _ = p.zero_rows.push((r, aux));
            }
            for j in 0..MAX_COLS {
                let k = ap as i64 - 2 * j as i64;
                p.rows[r][j] = if k >= 1 {
                    p.rows[r - 1][j] * k as f64
                } else {
                    0.0
                };
            }
        }
        if p.rows[r][0] == 0.0 {
            let scale = p.rows[r]
                .iter()
                .fold(0.0f64, |m, &v| libm::fmax(m, libm::fabs(v)));
            let scale = if scale > 0.0 {
                scale
            } else {
                libm::fabs(p.rows[r - 1][0])
            };
            p.rows[r][0] = eps * scale;
            p.used_eps = true;
            let _ = p.zero_first.push(power);
        }
    }
    p
}

fn signs(p: &Pass) -> [i8; MAX_DEGREE + 1] {
    let mut s = [0i8; MAX_DEGREE + 1];
    for (k, row) in p.rows[..p.n_rows].iter().enumerate() {
        s[k] = if row[0] > 0.0 {
            1
        } else if row[0] < 0.0 {
            -1
        } else {
            0
        };
    }
    s
}

fn sign_changes(s: &[i8]) -> usize {
    s.windows(2).filter(|w| w[0] * w[1] < 0).count()
}

/// `q = g·r` with `g = gcd(even part, odd part)` of degree ≥ 1: the tables of `g` and `r`.
fn symmetric_split(q: &Poly) -> Result<Option<(Poly, Routh, Routh)>, RouthError> {
    let (Some(e), Some(o)) = (q.parity_part(false), q.parity_part(true)) else {
        return Ok(None);
    };
    let g = e.gcd(&o, GCD_TOL);
    if g.degree() == 0 || g.degree() == q.degree() {
        return Ok(None);
    }
    let (Some(r), None) = q.div_rem(&g, GCD_TOL) else {
        return Ok(None);
    };
    // r has no symmetric factor left and g has no odd part: neither splits again.
    Ok(Some((g, Routh::new(&g)?, Routh::new(&r)?)))
}

impl Routh {
    /// Build the table for `p` (any sign of the leading coefficient).
    pub fn new(p: &Poly) -> Result<Routh, RouthError> {
        let all_roots = roots(p).map_err(RouthError::Roots)?;
        let (origin, q) = p.strip_origin_roots();
        let mut special: Vec<SpecialCase, 16> = Vec::new();
        let push = |s: &mut Vec<SpecialCase, 16>, c: SpecialCase| {
            s.push(c).map_err(|_| RouthError::TooManySpecialCases)
        };
        if origin > 0 {
            push(&mut special, SpecialCase::OriginRoots { count: origin })?;
        }
        let mut pass = build(&q, EPSILONS[0]);
        let mut epsilon = None;
        if pass.used_eps {
            let mid = build(&q, EPSILONS[1]);
            let last = build(&q, EPSILONS[2]);
            if signs(&mid) != signs(&last) {
                push(&mut special, SpecialCase::EpsilonInconclusive)?;
            }
            pass = last;
            epsilon = Some(EPSILONS[2]);
        }
        let sg = signs(&pass);
        let n_rows = pass.n_rows;
        let changes = sign_changes(&sg[..n_rows]);
        // Zero rows and ε rows in table order.
        let mut jw_table = origin;
        let mut repeated_jw = origin >= 2;
        for (k, &(r, aux)) in pass.zero_rows.iter().enumerate() {
            let below = sign_changes(&sg[r - 1..n_rows]);
            let jw = aux.degree().saturating_sub(2 * below);
            if k == 0 {
                jw_table += jw;
            } else if jw > 0 {
                repeated_jw = true;
            }
            push(
                &mut special,
                SpecialCase::ZeroRow {
                    power: q.degree() - r,
                    aux,
                    jw_roots: jw,
                },
            )?;
        }
        for &power in &pass.zero_first {
            push(&mut special, SpecialCase::ZeroFirstElement { power })?;
        }
        let mut rhp_table = changes;
        if pass.used_eps {
            if let Some((g, tg, tr)) = symmetric_split(&q)? {
                rhp_table = tg.rhp_roots() + tr.rhp_roots();
                jw_table = origin + tg.jw_roots() + tr.jw_roots();
                repeated_jw = origin >= 2 || tg.repeated_jw() || tr.repeated_jw();
                push(
                    &mut special,
                    SpecialCase::SymmetricFactor {
                        factor: g,
                        rhp_roots: tg.rhp_roots(),
                        jw_roots: tg.jw_roots(),
                    },
                )?;
            }
        }
        let (_, jw_r, rhp_r) = all_roots.count_halves();
        if jw_r != jw_table || rhp_r != rhp_table {
            push(
                &mut special,
                SpecialCase::RootsDisagree {
                    rhp_from_roots: rhp_r,
                    jw_from_roots: jw_r,
                },
            )?;
        }
        Ok(Routh {
            poly: q,
            rows: pass.rows,
            n_rows,
            epsilon,
            special,
            sign_changes: changes,
            rhp_table,
            jw_table,
            repeated_jw: repeated_jw || all_roots.has_repeated_axis_root(),
            roots: all_roots,
            rhp_from_roots: rhp_r,
            jw_from_roots: jw_r,
        })
    }

    /// The polynomial the table was built from (roots at the origin divided out).
    pub fn reduced_poly(&self) -> &Poly {
        &self.poly
    }

    /// Rows of the table, top (`s^n`) first; ε entries hold the smallest ε used.
    pub fn rows(&self) -> &[[f64; MAX_COLS]] {
        &self.rows[..self.n_rows]
    }

    /// Power of `s` of row `i`.
    pub fn row_power(&self, i: usize) -> usize {
        self.n_rows - 1 - i
    }

    /// First column of the table.
    pub fn first_column(&self) -> impl Iterator<Item = f64> + '_ {
        self.rows().iter().map(|r| r[0])
    }

    /// The relative ε used in the final table, if any.
    pub fn epsilon(&self) -> Option<f64> {
        self.epsilon
    }

    /// Special cases met (empty for a regular table).
    pub fn special_cases(&self) -> &[SpecialCase] {
        &self.special
    }

    /// Sign changes in the first column (= RHP roots by the Routh criterion).
    pub fn sign_changes(&self) -> usize {
        self.sign_changes
    }

    /// RHP roots by the table (equal to [`Routh::sign_changes`] unless a
    /// [`SpecialCase::SymmetricFactor`] was split off).
    pub fn rhp_roots(&self) -> usize {
        self.rhp_table
    }

    /// jω-axis roots by the table (with multiplicity, including the origin).
    pub fn jw_roots(&self) -> usize {
        self.jw_table
    }

    /// Some jω root is repeated (table or roots).
    pub fn repeated_jw(&self) -> bool {
        self.repeated_jw
    }

    /// The roots of the full polynomial (cross-check).
    pub fn roots(&self) -> &Roots {
        &self.roots
    }

    /// Table and roots give the same RHP and jω counts.
    pub fn roots_agree(&self) -> bool {
        self.rhp_from_roots == self.rhp_table && self.jw_from_roots == self.jw_table
    }

    /// Asymptotically stable: no RHP and no jω root, by the table and by the roots.
    pub fn stable(&self) -> bool {
        self.rhp_table == 0
            && self.jw_table == 0
            && self.rhp_from_roots == 0
            && self.jw_from_roots == 0
    }

    /// Marginally stable: no RHP root, simple jω roots only.
    pub fn marginal(&self) -> bool {
        self.sign_changes == 0
            && self.rhp_from_roots == 0
            && self.jw_roots() > 0
            && !self.repeated_jw
    }
}

impl core::error::Error for RouthError {}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(t: &str) -> Routh {
        Routh::new(&Poly::parse(t).unwrap()).unwrap()
    }

    fn col(r: &Routh) -> std::vec::Vec<f64> {
        r.first_column().collect()
    }

    #[test]
    fn regular_cubic_matches_closed_form() {
        // equations.md §4: cubic stable iff a2, a1, a0 > 0 and a2·a1 > a0; thesis table 6.44
        // row h/c 0.06 (9.063·2.399 = 21.74 > 7.599). First column 1, a2, (a2a1 − a0)/a2, a0.
        let r = table("s^3 + 9.063 s^2 + 2.399 s + 7.599");
        let c = col(&r);
        assert_eq!(c[0], 1.0);
        assert_eq!(c[1], 9.063);
        assert!((c[2] - (9.063 * 2.399 - 7.599) / 9.063).abs() < 1e-12);
        assert_eq!(c[3], 7.599);
        assert!(r.stable() && r.special_cases().is_empty() && r.roots_agree());
        // a2·a1 < a0: s^3 + s^2 + s + 2 has two RHP roots.
        let r = table("s^3 + s^2 + s + 2");
        assert_eq!((r.rhp_roots(), r.jw_roots(), r.stable()), (2, 0, false));
    }

    #[test]
    fn nise_example_6_2_zero_first_element() {
        // Nise, Control Systems Engineering, Example 6.2 (ε method): T(s) = 10/(s^5 + 2s^4 +
        // 3s^3 + 6s^2 + 5s + 3); zero at s^3; two sign changes -> two RHP poles.
        let r = table("s^5 + 2 s^4 + 3 s^3 + 6 s^2 + 5 s + 3");
        assert!(
            r.special_cases()
                .contains(&SpecialCase::ZeroFirstElement { power: 3 })
        );
        assert_eq!(r.sign_changes(), 2);
        assert_eq!((r.rhp_roots(), r.jw_roots()), (2, 0));
        assert!(r.roots_agree() && !r.stable());
        // The s^3 entry is ε (> 0), the s^2 entry (6ε − 7)/ε → −∞.
        let c = col(&r);
        assert!(
            c[2] > 0.0 && c[2] < 1e-6 && c[3] < -1e6 && c[5] > 0.0,
            "{c:?}"
        );
    }

    #[test]
    fn nise_example_6_4_zero_row() {
        // Nise Example 6.4: s^5 + 7s^4 + 6s^3 + 42s^2 + 8s + 56; zero row at s^3; auxiliary
        // P(s) = s^4 + 6s^2 + 8 (row s^4 divided by 7 in the book), dP/ds = 4s^3 + 12s; no
        // sign change: 4 jω roots (±j√2, ±j2), one LHP root (−7); marginal, not stable.
        let r = table("s^5 + 7 s^4 + 6 s^3 + 42 s^2 + 8 s + 56");
        let Some(SpecialCase::ZeroRow {
            power,
            aux,
            jw_roots,
        }) = r.special_cases().first()
        else {
            panic!("{:?}", r.special_cases());
        };
        assert_eq!((*power, *jw_roots), (3, 4));
        assert_eq!(aux.coeffs(), [7.0, 0.0, 42.0, 0.0, 56.0]);
        assert_eq!(r.rows()[2][..2], [28.0, 84.0]);
        assert_eq!((r.sign_changes(), r.jw_roots()), (0, 4));
        assert!(r.roots_agree() && !r.stable() && r.marginal());
    }

    #[test]
    fn repeated_jw_pair_is_unstable() {
        // (s^2 + 1)^2 (s + 1): aux s^4 + 2s^2 + 1, then a second zero row with aux s^2 + 1,
        // so ±j are double roots: no sign change, yet unstable (t·sin t growth).
        let r = table("s^5 + s^4 + 2 s^3 + 2 s^2 + s + 1");
        let zero_rows: std::vec::Vec<_> = r
            .special_cases()
            .iter()
            .filter_map(|c| match c {
                SpecialCase::ZeroRow {
                    power, jw_roots, ..
                } => Some((*power, *jw_roots)),
                _ => None,
            })
            .collect();
        assert_eq!(zero_rows, [(3, 4), (1, 2)]);
        assert_eq!((r.sign_changes(), r.jw_roots()), (0, 4));
        assert!(r.repeated_jw() && !r.marginal() && !r.stable());
    }

    #[test]
    fn zero_row_then_epsilon_and_origin_roots() {
        // s^4 − 1 = (s − 1)(s + 1)(s^2 + 1): zero row at s^3 (aux s^4 − 1), then a zero
        // first element at s^2; one sign change (root +1) and two jω roots.
        let r = table("s^4 - 1");
        assert_eq!((r.rhp_roots(), r.jw_roots()), (1, 2));
        assert!(r.roots_agree());
        let names: std::vec::Vec<_> = r.special_cases().iter().map(|c| c.name()).collect();
        assert_eq!(names, ["zero_row", "zero_first_element"]);
        // s^3 + 2s^2 + s = s (s + 1)^2: one simple root at the origin, marginal.
        let r = table("s^3 + 2 s^2 + s");
        assert_eq!(r.special_cases()[0], SpecialCase::OriginRoots { count: 1 });
        assert!(r.marginal() && !r.stable());
        // s^2 (s + 1): double root at the origin, unstable.
        let r = table("s^3 + s^2");
        assert!(r.repeated_jw() && !r.marginal());
        // Negative leading coefficient: same roots as the negated polynomial.
        let r = table("-s^3 - 9.063 s^2 - 2.399 s - 7.599");
        assert!(r.stable());
    }

    #[test]
    fn epsilon_table_hiding_jw_roots_is_caught() {
        // (s − 1)^2 (s^2 + 1)(s^2 + 2s + 2) = s^6 − 2s^3 + s^2 − 2s + 2 (found by the
        // property test below): a zero first element at s^5 and the ε table shows 4 sign
        // changes and no zero row, hiding ±j. gcd(even, odd) = s^2 + 1 is split off: the
        // counts become 2 RHP (the double root at 1) and 2 jω roots, as the roots say.
        let r = table("s^6 - 2 s^3 + s^2 - 2 s + 2");
        assert_eq!(r.sign_changes(), 4);
        assert_eq!((r.rhp_roots(), r.jw_roots()), (2, 2));
        assert!(r.roots_agree());
        let split = r.special_cases().iter().find_map(|c| match c {
            SpecialCase::SymmetricFactor {
                factor,
                rhp_roots,
                jw_roots,
            } => Some((factor.coeffs().to_vec(), *rhp_roots, *jw_roots)),
            _ => None,
        });
        assert_eq!(split, Some((std::vec![1.0, 0.0, 1.0], 0, 2)));
        assert!(!r.stable() && !r.marginal());
    }

    #[test]
    fn epsilon_example_with_two_rhp_roots() {
        // s^4 + s^3 + 2s^2 + 2s + 3 (worked by hand): zero at s^2, first column
        // 1, 1, ε, 2 − 3/ε, 3 → two sign changes, two RHP roots (numpy.roots: 0.40574 ± 1.29283j).
        let r = table("s^4 + s^3 + 2 s^2 + 2 s + 3");
        assert_eq!((r.rhp_roots(), r.jw_roots()), (2, 0));
        assert!(r.roots_agree());
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use proptest::prelude::*;

    /// A factor with known root locations: `(s + a)` or `(s² + b s + c)`, c > 0.
    #[derive(Debug, Clone)]
    enum Factor {
        Real(i32),
        Quad(i32, i32),
    }

    fn factor() -> impl Strategy<Value = Factor> {
        prop_oneof![
            (-3i32..=3)
                .prop_filter("non-zero", |a| *a != 0)
                .prop_map(Factor::Real),
            ((-3i32..=3), (1i32..=4)).prop_map(|(b, c)| Factor::Quad(b, c)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]
        /// Products of factors with known roots: the table's RHP and jω counts (with
        /// multiplicity) equal the construction's, whatever special cases occur.
        #[test]
        fn counts_match_the_construction(fs in proptest::collection::vec(factor(), 1..=5)) {
            let mut p = Poly::from_descending(&[1.0]).unwrap();
            let (mut rhp, mut jw) = (0usize, 0usize);
            for f in &fs {
                let q = match *f {
                    Factor::Real(a) => {
                        if a < 0 { rhp += 1; }
                        Poly::from_descending(&[1.0, a as f64]).unwrap()
                    }
                    Factor::Quad(b, c) => {
                        match b.signum() { 1 => {}, -1 => rhp += 2, _ => jw += 2 }
                        Poly::from_descending(&[1.0, b as f64, c as f64]).unwrap()
                    }
                };
                match p.mul(&q) { Some(r) => p = r, None => return Ok(()) }
            }
            let t = Routh::new(&p).unwrap();
            prop_assert_eq!((t.rhp_roots(), t.jw_roots()), (rhp, jw), "{} {:?}", p, t.special_cases());
            prop_assert_eq!(t.stable(), rhp == 0 && jw == 0);
        }
    }
}
