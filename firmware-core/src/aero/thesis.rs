//! The thesis's own ground-effect factors (Saputra 2011 §4.1, equations.md §3), kept as a
//! labelled option to reproduce its tables; not the physics wigbench recommends.
//!
//! * σ = (1 − 1.32 h/c) / (1.05 + 7.4 h/c) (Wieselsberger's factor, but the thesis writes it in
//!   h/c; Wieselsberger, NACA TM 77, has h/b).
//! * Endplates (Hemke, NACA Rep. 267): σ_e = 1.66 (2 he/c) / (1 + 1.66 (2 he/c)).
//! * C_L(IGE) = C_L(OGE) / sqrt(1 − σ) (and / sqrt(1 − σ_e) with endplates), the thesis's own
//!   lift scaling; C_Di(IGE) = (1 − σ)(1 − σ_e) C_L(IGE)² / (π AR).

/// Ground factor σ(h/c) as the thesis writes it.
pub fn sigma(h_over_c: f64) -> f64 {
    (1.0 - 1.32 * h_over_c) / (1.05 + 7.4 * h_over_c)
}

/// Endplate factor σ_e(he/c) (0 without endplates).
pub fn sigma_endplate(he_over_c: f64) -> f64 {
    let x = 1.66 * 2.0 * he_over_c;
    x / (1.0 + x)
}

/// (C_L, C_Di) in ground effect from the out-of-ground lift coefficient, as the thesis does it.
/// `h_over_c = None` is out of ground effect (σ = 0).
pub fn scale(cl_oge: f64, h_over_c: Option<f64>, he_over_c: f64, aspect_ratio: f64) -> (f64, f64) {
    let s = h_over_c.map_or(0.0, sigma).clamp(0.0, 0.999);
    let se = sigma_endplate(he_over_c).clamp(0.0, 0.999);
    let cl = cl_oge / libm::sqrt(1.0 - s) / libm::sqrt(1.0 - se);
    let cdi = (1.0 - s) * (1.0 - se) * cl * cl / (core::f64::consts::PI * aspect_ratio);
    (cl, cdi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_endplate_ratio() {
        // Thesis Tables 6.7/6.1, 6.8/6.2, 6.10/6.4 (vlm_validation_rectangular_wing.csv, rows
        // alpha 0): CL with endplates / without = 0.391986/0.357952 = 1.09508; 0.429812/0.392494
        // = 1.09508; 0.302222/0.275981 = 1.09508. That is 1/sqrt(1 − σ_e) at he/c = 0.06 (the
        // UTM model's endplate), not at Jung's 0.05: the thesis used 0.06 for both.
        let r = scale(1.0, None, 0.06, 1.0).0;
        for t in [0.391_986_373 / 0.357_952_302, 0.429_811_761 / 0.392_493_514] {
            assert!((r - t).abs() < 2e-5, "{r} vs {t}");
        }
        assert!((scale(1.0, None, 0.05, 1.0).0 - 1.0798).abs() < 1e-4);
        // σ(0.1) = 0.868/1.79.
        assert!((sigma(0.1) - 0.868 / 1.79).abs() < 1e-15);
    }
}
