//! Profile drag from skin friction: turbulent flat plate with a thickness form factor.
//!
//! * Reynolds number Re = V c / ν (speed m/s, chord m, kinematic viscosity m²/s).
//! * Turbulent flat-plate mean skin friction, Prandtl–Schlichting:
//!   C_f = 0.455 / (log10 Re)^2.58 (Schlichting, *Boundary-Layer Theory*, eq. 21.16).
//! * Wing form factor, Hoerner (*Fluid-Dynamic Drag*, 1965, ch. 6): FF = 1 + 2 (t/c) + 60 (t/c)⁴.
//! * Wetted area of a wing, Raymer (*Aircraft Design*, §12.3): S_wet = S (1.977 + 0.52 t/c).
//! * Endplates: thin flat plates, both faces wetted, FF = 1.
//!
//! C_D0 = C_f · FF · S_wet / S_ref. The model assumes a fully turbulent boundary layer (the
//! tripped-or-not state of the experiments is not known), which is conservative at Re ~ 10⁵.

/// Kinematic viscosity of air at 15 °C, 101 325 Pa (ISA), m²/s.
pub const NU_AIR_15C: f64 = 1.4607e-5;

/// Reynolds number from speed (m/s), chord (m) and kinematic viscosity (m²/s).
pub fn reynolds(speed: f64, chord: f64, nu: f64) -> f64 {
    speed * chord / nu
}

/// Prandtl–Schlichting turbulent mean skin-friction coefficient; 0 for Re ≤ 10 (undefined).
pub fn cf_turbulent(re: f64) -> f64 {
    if re.is_nan() || re <= 10.0 {
        return 0.0;
    }
    0.455 / libm::pow(libm::log10(re), 2.58)
}

/// Hoerner's wing form factor for thickness ratio t/c.
pub fn form_factor(t_over_c: f64) -> f64 {
    1.0 + 2.0 * t_over_c + 60.0 * libm::pow(t_over_c, 4.0)
}

/// Profile-drag coefficient (on S_ref = wing area) of a wing of thickness `t_over_c` with two
/// endplates of total one-side area `endplate_area_over_s` (as a fraction of the wing area).
pub fn profile_drag(re: f64, t_over_c: f64, endplate_area_over_s: f64) -> f64 {
    let cf = cf_turbulent(re);
    let wing = cf * form_factor(t_over_c) * (1.977 + 0.52 * t_over_c);
    wing + cf * 2.0 * endplate_area_over_s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schlichting_values() {
        // C_f(1e6) = 0.455 / 6^2.58 = 0.004469 (Schlichting's table gives 0.00447).
        assert!((cf_turbulent(1e6) - 0.004_469).abs() < 2e-6);
        assert_eq!(cf_turbulent(0.0), 0.0);
        // NACA xx09: FF = 1 + 0.18 + 60 · 0.09⁴ = 1.18394.
        assert!((form_factor(0.09) - 1.183_937).abs() < 1e-6);
    }
}
