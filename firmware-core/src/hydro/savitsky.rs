//! The Savitsky long-form procedure at one speed (equations.md §2).
//!
//! Steps, per speed V:
//! 1. `Cv = V/sqrt(g·b)`, `C_Lβ = Δ_h/(½ρV²b²)`; invert `C_Lβ = C_L0 − 0.0065·β·C_L0^0.6`
//!    ([`cl0_from_cl_beta`], convex in `C_L0`, one positive root, Brent).
//! 2. At each trial trim τ: solve `C_L0 = τ^1.1·(0.0120·λ^0.5 + 0.0055·λ^2.5/Cv²)` for λ
//!    ([`lambda_from_cl0`], monotonic, bracketed Newton in `s = sqrt(λ)`); then V1, Re, C_f,
//!    D_f, D, the centre of pressure `C_p = 0.75 − 1/(5.21·Cv²/λ² + 2.39)` and the lever arms
//!    `a = VCG − (b/4)·tanβ`, `c = LCG − C_p·λ·b`.
//! 3. The moment (bow-down positive) of the chosen [`Equilibrium`], minus the aerodynamic
//!    nose-up moment, is scanned over trim for sign changes; the first stable one (moment rising
//!    with trim) is refined by Brent ([`super::roots`]).
//! 4. At the root: `Lk − Lc = b·tanβ/(π·tanτ)`, `Lk + Lc = 2λb`, transom draft `Lk·sinτ`,
//!    thrust along the thrust line from the balance along the keel `T·cosε = Δ_h·sinτ + D_f`,
//!    effective power `D·V`; then the validity flags.
//!
//! No panics; no heap.

use super::flags::{Flag, Flags};
use super::friction::FrictionLine;
use super::roots::brent_with_values;
use super::{AeroLoad, Equilibrium, Hull, Options, Water};
use crate::units::deg_to_rad;

/// Savitsky's range of validity (equations.md §2).
pub mod range {
    /// Lowest speed coefficient of the lift equation.
    pub const CV_MIN: f64 = 0.60;
    /// Speed coefficient below which the hull is not yet planing (warning only).
    pub const CV_PLANING: f64 = 1.0;
    /// Highest speed coefficient.
    pub const CV_MAX: f64 = 13.0;
    /// Trim range, degrees.
    pub const TRIM_MIN_DEG: f64 = 2.0;
    /// Trim range, degrees.
    pub const TRIM_MAX_DEG: f64 = 15.0;
    /// Highest mean wetted length-beam ratio.
    pub const LAMBDA_MAX: f64 = 4.0;
    /// Highest deadrise, degrees.
    pub const DEADRISE_MAX_DEG: f64 = 30.0;
}

/// The equilibrium running state at one speed (all SI; angles in degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planing {
    /// Running trim τ, degrees.
    pub trim_deg: f64,
    /// Mean wetted length-beam ratio λ.
    pub lambda: f64,
    /// Wetted keel length Lk, m.
    pub keel_wetted_m: f64,
    /// Wetted chine length Lc, m (≤ 0: dry chines).
    pub chine_wetted_m: f64,
    /// Keel depth at the transom below the undisturbed surface, `Lk·sinτ`, m.
    pub transom_draft_m: f64,
    /// Mean bottom velocity V1, m/s.
    pub v1_mps: f64,
    /// Reynolds number `V1·λ·b/ν`.
    pub reynolds: f64,
    /// Friction coefficient C_f (without ΔC_f).
    pub cf: f64,
    /// Friction drag D_f (with ΔC_f), N, along the keel.
    pub friction_drag_n: f64,
    /// Total horizontal resistance `D = Δ_h·tanτ + D_f/cosτ`, N.
    pub drag_n: f64,
    /// Thrust along the thrust line, N.
    pub thrust_n: f64,
    /// Effective power `D·V`, W.
    pub effective_power_w: f64,
    /// Centre of pressure, m forward of the transom (`C_p·λ·b`).
    pub centre_of_pressure_m: f64,
    /// Lift coefficient of the flat plate C_L0.
    pub cl0: f64,
    /// Load the water carries Δ_h, N.
    pub hull_load_n: f64,
    /// Lever arm c (CG forward of the centre of pressure), m.
    pub c_m: f64,
    /// Lever arm a (friction line below the CG), m.
    pub a_m: f64,
}

/// The result at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedResult {
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Speed coefficient `V/sqrt(g·b)`.
    pub cv: f64,
    /// Validity flags.
    pub flags: Flags,
    /// The equilibrium state, `None` when none was found (or the input is invalid, or the
    /// craft is airborne).
    pub planing: Option<Planing>,
}

impl SpeedResult {
    /// An equilibrium exists and no invalidating flag is set.
    pub fn valid(&self) -> bool {
        self.planing.is_some() && !self.flags.invalidating()
    }

    fn without_state(speed_mps: f64, cv: f64, mut flags: Flags, flag: Flag) -> SpeedResult {
        flags.set(flag);
        SpeedResult {
            speed_mps,
            cv,
            flags,
            planing: None,
        }
    }
}

/// `x^y` for `x > 0` as `exp(y·ln x)`: relative error about `|y·ln x|·ε` (≈ 1e-15 here), at a
/// fraction of the cost of `libm::pow`, whose correctly-rounded slow path dominated the sweep.
#[inline]
fn powf(x: f64, y: f64) -> f64 {
    libm::exp(y * libm::log(x))
}

/// Invert `C_Lβ = C_L0 − 0.0065·β·C_L0^0.6` (β in degrees) for `C_L0 > 0`.
///
/// `g(x) = x − k·x^0.6 − C_Lβ` (k = 0.0065β) is convex with `g(0) < 0`, so it has exactly one
/// positive root, bracketed by `[C_Lβ, 2·(C_Lβ + k)]` for `k < 0.5` (β < 76°). Newton's method
/// from the fixed-point start `C_Lβ + k·C_Lβ^0.6` (left of the root), kept inside the bracket by
/// bisection, converges in a few steps. `None` for non-positive or non-finite input or β outside
/// `[0, 75]`.
pub fn cl0_from_cl_beta(cl_beta: f64, beta_deg: f64) -> Option<f64> {
    let k = 0.0065 * beta_deg;
    if !(cl_beta.is_finite() && cl_beta > 0.0 && (0.0..0.49).contains(&k)) {
        return None;
    }
    if k == 0.0 {
        return Some(cl_beta);
    }
    let (mut lo, mut hi) = (cl_beta, 2.0 * (cl_beta + k));
    let mut x = cl_beta + k * powf(cl_beta, 0.6);
    for _ in 0..100 {
        let x06 = powf(x, 0.6);
        let g = x - k * x06 - cl_beta;
        if g > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let dg = 1.0 - 0.6 * k * x06 / x;
        let mut next = x - g / dg;
        if !(next >= lo && next <= hi) {
            next = 0.5 * (lo + hi);
        }
        // Quadratic convergence: a step of 1e-8 relative leaves ~1e-16.
        if libm::fabs(next - x) <= 1e-8 * x {
            return Some(next);
        }
        x = next;
    }
    None
}

/// Solve `C_L0 = τ^1.1·(0.0120·λ^0.5 + 0.0055·λ^2.5/Cv²)` for λ at trim `tau_deg`.
///
/// With `s = sqrt(λ)` and `A = τ^1.1` the right side is `A·(0.012·s + 0.0055·s⁵/Cv²)`, strictly
/// increasing and convex in s. Each term alone reaching `C_L0` gives `s1`, `s2`; the root lies
/// in `[min(s1/2, s2/2^0.2), min(s1, s2)]`, and Newton from the upper end stays in it
/// (monotone convergence of Newton on a convex increasing function), kept there by bisection if
/// rounding ever pushes it out. `None` for non-positive or non-finite input.
pub fn lambda_from_cl0(cl0: f64, tau_deg: f64, cv: f64) -> Option<f64> {
    if !(cl0 > 0.0 && tau_deg > 0.0 && cv > 0.0 && cl0.is_finite() && cv.is_finite()) {
        return None;
    }
    let a = powf(tau_deg, 1.1);
    let q = 0.0055 / (cv * cv);
    lambda_from_cl0_a(cl0, a, q, powf(cl0 / (q * a), 0.2), f64::NAN).map(|s| s * s)
}

/// The root `s = sqrt(λ)` with `a = τ^1.1`, `q = 0.0055/Cv²` and `s2 = (C_L0/(q·a))^0.2`
/// precomputed (`s2 = ∞`: use the loose bracket `[0, s1]`). Newton starts from `guess` when it lies inside the bracket (the previous trim's
/// root, during a scan), else from the upper end.
fn lambda_from_cl0_a(cl0: f64, a: f64, q: f64, s2: f64, guess: f64) -> Option<f64> {
    let s1 = cl0 / (0.012 * a);
    let (mut lo, mut hi) = if s2.is_finite() {
        let l1 = 0.5 * s1;
        let l2 = s2 * 0.870_550_563_296_124; // 2^-0.2
        (if l1 < l2 { l1 } else { l2 }, if s1 < s2 { s1 } else { s2 })
    } else {
        // Loose bracket [0, s1] (caller has a good start).
        (0.0, s1)
    };
    if !(hi.is_finite() && hi > 0.0 && lo >= 0.0) {
        return None;
    }
    let mut s = if guess > lo && guess < hi { guess } else { hi };
    for _ in 0..100 {
        let s4 = (s * s) * (s * s);
        let p = a * (0.012 * s + q * s4 * s) - cl0;
        if p > 0.0 {
            hi = s;
        } else {
            lo = s;
        }
        let dp = a * (0.012 + 5.0 * q * s4);
        let mut next = s - p / dp;
        if !(next >= lo && next <= hi) {
            next = 0.5 * (lo + hi);
        }
        // Quadratic convergence: after a step of relative size 1e-8 the new iterate is good
        // to about 1e-16 relative.
        if libm::fabs(next - s) <= 1e-8 * s {
            return Some(next);
        }
        s = next;
    }
    None
}

/// Everything that is fixed at one speed.
struct Case {
    /// Last λ root `sqrt(λ)`, the Newton start of the next trial trim (scan and Brent move in
    /// small steps).
    /// (root, ln τ, local exponent m = d ln F/d ln s) of the last λ solve.
    guess: core::cell::Cell<(f64, f64, f64)>,
    /// The last evaluation (trim, state): Brent's answer is usually its last point, so the
    /// final state need not be computed again.
    last: core::cell::Cell<Option<(f64, AtTrim)>>,
    v: f64,
    cv: f64,
    cl0: f64,
    q: f64,
    ln_cl0_over_q: f64,
    sin_eps: f64,
    cos_eps: f64,
    load: f64,
    beta: f64,
    b: f64,
    b_over_nu: f64,
    /// `ρ·b²/(2·cosβ)`: D_f = (C_f + ΔC_f)·friction_factor·V1²·λ.
    friction_factor: f64,
    a: f64,
    lcg: f64,
    f: f64,
    friction: FrictionLine,
    delta_cf: f64,
    equilibrium: Equilibrium,
    m_aero: f64,
}

/// Quantities at one trial trim.
#[derive(Clone, Copy)]
struct AtTrim {
    lambda: f64,
    v1: f64,
    re: f64,
    cf: f64,
    df: f64,
    d: f64,
    lp: f64,
    c: f64,
    moment: f64,
}

impl Case {
    fn at(&self, tau_deg: f64) -> Option<AtTrim> {
        if let Some((t, s)) = self.last.get() {
            if t == tau_deg {
                return Some(s);
            }
        }
        let ln_tau = libm::log(tau_deg);
        self.at_with(tau_deg, ln_tau, libm::exp(1.1 * ln_tau))
    }

    /// [`Case::at`] with `ln τ` and `τ^1.1` supplied (the scan steps them geometrically).
    fn at_with(&self, tau_deg: f64, ln_tau: f64, a11: f64) -> Option<AtTrim> {
        let t = deg_to_rad(tau_deg);
        let (sin_t, cos_t) = libm::sincos(t);
        let inv_cos = 1.0 / cos_t;
        // Predict the root from the last one: F(s) = 0.012·s + q·s⁵ behaves locally as s^m,
        // and F = C_L0/τ^1.1, so s scales as τ^(−1.1/m).
        let (s_prev, ln_tau_prev, m_prev) = self.guess.get();
        // Only a Newton start: exp(z) to second order is plenty.
        let z = -1.1 / m_prev * (ln_tau - ln_tau_prev);
        let guess = s_prev * (1.0 + z * (1.0 + 0.5 * z));
        let s1 = self.cl0 / (0.012 * a11);
        // With a previous root to start from, [0, s1] is bracket enough (p(0) < 0 < p(s1));
        // without one, the tight bracket needs s2 = (C_L0/(q·τ^1.1))^0.2.
        let s2 = if guess > 0.0 && guess < s1 {
            f64::INFINITY
        } else {
            libm::exp(0.2 * (self.ln_cl0_over_q - 1.1 * ln_tau))
        };
        let root = lambda_from_cl0_a(self.cl0, a11, self.q, s2, guess)?;
        let lin = 0.012 * root;
        let quint = self.q * (root * root) * (root * root) * root;
        self.guess
            .set((root, ln_tau, (lin + 5.0 * quint) / (lin + quint)));
        let lambda = root * root;
        let inv_lambda = 1.0 / lambda;
        // x = 0.012·λ^0.5·τ^1.1, and x^0.6 through ln x.
        let x = 0.012 * root * a11;
        let x06 = libm::exp(0.6 * libm::log(x));
        let arg = 1.0 - (x - 0.0065 * self.beta * x06) * inv_lambda * inv_cos;
        if arg.is_nan() || arg <= 0.0 {
            return None;
        }
        let v1 = self.v * libm::sqrt(arg);
        let re = v1 * lambda * self.b_over_nu;
        let cf = self.friction.cf(re)?;
        let df = (cf + self.delta_cf) * self.friction_factor * v1 * v1 * lambda;
        let d = (self.load * sin_t + df) * inv_cos;
        let r = self.cv * inv_lambda;
        let cp = 0.75 - 1.0 / (5.21 * r * r + 2.39);
        let lp = cp * lambda * self.b;
        let c = self.lcg - lp;
        let hydro = match self.equilibrium {
            Equilibrium::Simple => self.load * c,
            Equilibrium::General => {
                let s_te = sin_t * self.cos_eps + cos_t * self.sin_eps;
                self.load * ((1.0 - sin_t * s_te) * c * inv_cos - self.f * sin_t)
                    + df * (self.a - self.f)
            }
        };
        let moment = hydro - self.m_aero;
        if !moment.is_finite() {
            return None;
        }
        let state = AtTrim {
            lambda,
            v1,
            re,
            cf,
            df,
            d,
            lp,
            c,
            moment,
        };
        self.last.set(Some((tau_deg, state)));
        Some(state)
    }

    fn moment(&self, tau_deg: f64) -> f64 {
        self.at(tau_deg).map_or(f64::NAN, |s| s.moment)
    }
}

fn positive_finite(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// Solve the Savitsky equilibrium of `hull` in `water` at `speed_mps` with aerodynamic load
/// `aero`.
pub fn solve(
    hull: &Hull,
    water: &Water,
    speed_mps: f64,
    aero: AeroLoad,
    opts: &Options,
) -> SpeedResult {
    let mut flags = Flags::NONE;
    let inputs_ok = positive_finite(speed_mps)
        && positive_finite(hull.weight_n)
        && positive_finite(hull.beam_m)
        && positive_finite(hull.length_m)
        && positive_finite(water.rho_kg_m3)
        && positive_finite(water.nu_m2_s)
        && positive_finite(water.g_m_s2)
        && hull.deadrise_deg.is_finite()
        && (0.0..75.0).contains(&hull.deadrise_deg)
        && hull.lcg_m.is_finite()
        && hull.vcg_m.is_finite()
        && hull.thrust_angle_deg.is_finite()
        && libm::fabs(hull.thrust_angle_deg) < 80.0
        && hull.thrust_offset_m.is_finite()
        && aero.lift_n.is_finite()
        && aero.pitch_moment_nm.is_finite()
        && opts.delta_cf.is_finite()
        && positive_finite(opts.trim_scan_min_deg)
        && opts.trim_scan_max_deg > opts.trim_scan_min_deg
        && opts.trim_scan_max_deg < 89.0
        && opts.trim_scan_steps > 0
        && positive_finite(opts.trim_tol_deg);
    if !inputs_ok {
        return SpeedResult::without_state(speed_mps, f64::NAN, flags, Flag::InvalidInput);
    }
    let b = hull.beam_m;
    let cv = speed_mps / libm::sqrt(water.g_m_s2 * b);
    if cv < range::CV_MIN {
        flags.set(Flag::CvBelowRange);
    } else if cv < range::CV_PLANING {
        flags.set(Flag::PrePlaning);
    }
    if cv > range::CV_MAX {
        flags.set(Flag::CvAboveRange);
    }
    if hull.deadrise_deg > range::DEADRISE_MAX_DEG {
        flags.set(Flag::DeadriseAboveRange);
    }
    let load = hull.weight_n - aero.lift_n;
    if load <= 0.0 {
        return SpeedResult::without_state(speed_mps, cv, flags, Flag::Airborne);
    }
    let cl_beta = load / (0.5 * water.rho_kg_m3 * speed_mps * speed_mps * b * b);
    let Some(cl0) = cl0_from_cl_beta(cl_beta, hull.deadrise_deg) else {
        return SpeedResult::without_state(speed_mps, cv, flags, Flag::NoEquilibrium);
    };
    let beta = deg_to_rad(hull.deadrise_deg);
    let tan_beta = libm::tan(beta);
    let q = 0.0055 / (cv * cv);
    let eps = deg_to_rad(hull.thrust_angle_deg);
    let case = Case {
        guess: core::cell::Cell::new((f64::NAN, 0.0, 1.0)),
        last: core::cell::Cell::new(None),
        v: speed_mps,
        cv,
        cl0,
        q,
        ln_cl0_over_q: libm::log(cl0 / q),
        sin_eps: libm::sin(eps),
        cos_eps: libm::cos(eps),
        load,
        beta: hull.deadrise_deg,
        b,
        b_over_nu: b / water.nu_m2_s,
        friction_factor: water.rho_kg_m3 * b * b / (2.0 * libm::cos(beta)),
        a: hull.vcg_m - 0.25 * b * tan_beta,
        lcg: hull.lcg_m,
        f: hull.thrust_offset_m,
        friction: opts.friction,
        delta_cf: opts.delta_cf,
        equilibrium: opts.equilibrium,
        m_aero: aero.pitch_moment_nm,
    };

    // Sign-change scan over trim, geometric spacing (equal steps in ln τ: λ depends on τ^1.1,
    // and the low trims of fast, light hulls get as fine a grid as the high ones).
    let n = opts.trim_scan_steps;
    let ratio =
        libm::exp(libm::log(opts.trim_scan_max_deg / opts.trim_scan_min_deg) / f64::from(n));
    let ln_ratio = libm::log(ratio);
    let mut tau = opts.trim_scan_min_deg;
    let mut ln_tau = libm::log(tau);
    let mut a11 = libm::exp(1.1 * ln_tau);
    let a11_ratio = libm::exp(1.1 * ln_ratio);
    let mut prev: Option<(f64, f64)> = None;
    let mut stable: Option<(f64, f64, f64, f64)> = None;
    let mut unstable: Option<(f64, f64, f64, f64)> = None;
    let mut crossings = 0u32;
    for i in 0..=n {
        if i > 0 {
            tau *= ratio;
            ln_tau += ln_ratio;
            a11 *= a11_ratio;
        }
        let m = case
            .at_with(tau, ln_tau, a11)
            .map_or(f64::NAN, |s| s.moment);
        if !m.is_finite() {
            prev = None;
            continue;
        }
        if let Some((t0, m0)) = prev {
            if m0 < 0.0 && m >= 0.0 {
                crossings += 1;
                stable = stable.or(Some((t0, tau, m0, m)));
            } else if m0 > 0.0 && m <= 0.0 {
                crossings += 1;
                unstable = unstable.or(Some((t0, tau, m0, m)));
            }
        }
        prev = Some((tau, m));
    }
    if crossings > 1 {
        flags.set(Flag::MultipleEquilibria);
    }
    let (t0, t1, m0, m1) = match (stable, unstable) {
        (Some(s), _) => s,
        (None, Some(u)) => {
            flags.set(Flag::UnstableEquilibrium);
            u
        }
        (None, None) => {
            return SpeedResult::without_state(speed_mps, cv, flags, Flag::NoEquilibrium);
        }
    };
    let root = brent_with_values(|t| case.moment(t), t0, t1, m0, m1, opts.trim_tol_deg, 200);
    let Some(tau) = root.ok().map(|r| r.x) else {
        return SpeedResult::without_state(speed_mps, cv, flags, Flag::NoEquilibrium);
    };
    let Some(s) = case.at(tau) else {
        return SpeedResult::without_state(speed_mps, cv, flags, Flag::NoEquilibrium);
    };

    let t = deg_to_rad(tau);
    let (sin_t, tan_t) = (libm::sin(t), libm::tan(t));
    let half_diff = b * tan_beta / (2.0 * core::f64::consts::PI * tan_t);
    let lk = s.lambda * b + half_diff;
    let lc = s.lambda * b - half_diff;
    let thrust = (load * sin_t + s.df) / case.cos_eps;
    let planing = Planing {
        trim_deg: tau,
        lambda: s.lambda,
        keel_wetted_m: lk,
        chine_wetted_m: lc,
        transom_draft_m: lk * sin_t,
        v1_mps: s.v1,
        reynolds: s.re,
        cf: s.cf,
        friction_drag_n: s.df,
        drag_n: s.d,
        thrust_n: thrust,
        effective_power_w: s.d * speed_mps,
        centre_of_pressure_m: s.lp,
        cl0,
        hull_load_n: load,
        c_m: s.c,
        a_m: case.a,
    };
    if tau < range::TRIM_MIN_DEG {
        flags.set(Flag::TrimBelowRange);
    }
    if tau > range::TRIM_MAX_DEG {
        flags.set(Flag::TrimAboveRange);
    }
    if s.lambda > range::LAMBDA_MAX {
        flags.set(Flag::LambdaAboveRange);
    }
    if lc <= 0.0 {
        flags.set(Flag::DryChines);
    }
    if lk > hull.length_m {
        flags.set(Flag::KeelBeyondHull);
    }
    SpeedResult {
        speed_mps,
        cv,
        flags,
        planing: Some(planing),
    }
}

/// Solve every speed of `speeds_mps` into `out` (element-wise; the shorter length wins), with
/// the aerodynamic load given per speed by `aero`. Returns the number of results written.
pub fn sweep<A: FnMut(f64) -> AeroLoad>(
    hull: &Hull,
    water: &Water,
    speeds_mps: &[f64],
    mut aero: A,
    opts: &Options,
    out: &mut [SpeedResult],
) -> usize {
    let mut n = 0;
    for (v, slot) in speeds_mps.iter().zip(out.iter_mut()) {
        *slot = solve(hull, water, *v, aero(*v), opts);
        n += 1;
    }
    n
}
