//! Corrections of a static rig calibration to test conditions (equations.md §1).
//!
//! * Air density: ρ = p/(287.05·T) (`firmware_core::units::air_density`, the one home of the
//!   formula); static thrust ∝ ρ·n²·D⁴·C_T, so a calibration made at ρ_cal gives
//!   `T_test = T_cal·ρ_test/ρ_cal` at the same RPM.
//! * Forward speed, ducted fan at constant total-pressure rise (momentum theory): with exit
//!   velocity `V_e0 = √(T0/(ρ·A_e))` and `x = V0/V_e0`, `T/T0 = 1 + x² − x·√(1 + x²)`,
//!   evaluated as `√(1+x²)/(√(1+x²) + x)` (same value, no cancellation for large x).
//!
//! Units: N, Pa, K, kg/m³, m², m/s. Invalid inputs (non-finite, non-positive where a positive
//! value is needed, negative speed) give `None`; nothing panics.

/// Air density, kg/m³, from pressure (Pa) and temperature (K).
pub fn air_density(pressure_pa: f64, temperature_k: f64) -> Option<f64> {
    (pressure_pa.is_finite()
        && temperature_k.is_finite()
        && pressure_pa > 0.0
        && temperature_k > 0.0)
        .then(|| firmware_core::units::air_density(pressure_pa, temperature_k))
}

/// Thrust at test density from thrust at calibration density: `T·ρ_test/ρ_cal`.
pub fn density_corrected(thrust_n: f64, rho_test: f64, rho_cal: f64) -> Option<f64> {
    (thrust_n.is_finite()
        && rho_test.is_finite()
        && rho_cal.is_finite()
        && rho_test > 0.0
        && rho_cal > 0.0)
        .then(|| thrust_n * rho_test / rho_cal)
}

/// Static-thrust exit velocity `V_e0 = √(T0/(ρ·A_e))`, m/s.
pub fn exit_velocity(static_thrust_n: f64, rho: f64, exit_area_m2: f64) -> Option<f64> {
    (static_thrust_n.is_finite()
        && static_thrust_n >= 0.0
        && rho > 0.0
        && exit_area_m2 > 0.0
        && rho.is_finite()
        && exit_area_m2.is_finite())
    .then(|| (static_thrust_n / (rho * exit_area_m2)).sqrt())
}

/// `T/T0 = 1 + x² − x·√(1 + x²)` for `x = V0/V_e0 ≥ 0`.
pub fn ducted_fan_thrust_ratio(x: f64) -> Option<f64> {
    (x.is_finite() && x >= 0.0).then(|| {
        let r = (1.0 + x * x).sqrt();
        r / (r + x)
    })
}

/// Thrust of a ducted fan at forward speed `V0` from its static thrust at the same RPM.
/// A stopped fan (T0 = 0) gives 0.
pub fn thrust_at_forward_speed(
    static_thrust_n: f64,
    v0_mps: f64,
    rho: f64,
    exit_area_m2: f64,
) -> Option<f64> {
    if !(v0_mps.is_finite() && v0_mps >= 0.0) {
        return None;
    }
    let ve0 = exit_velocity(static_thrust_n, rho, exit_area_m2)?;
    if ve0 == 0.0 {
        return Some(0.0);
    }
    Some(static_thrust_n * ducted_fan_thrust_ratio(v0_mps / ve0)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_speed_ratio_matches_equations_md() {
        // equations.md §1: 0.9095 at x = 0.1, 0.6910 at x = 0.5 (4 decimals).
        assert!((ducted_fan_thrust_ratio(0.1).unwrap() - 0.9095).abs() < 5e-5);
        assert!((ducted_fan_thrust_ratio(0.5).unwrap() - 0.6910).abs() < 5e-5);
        // Exact form: 1 + x² − x√(1+x²).
        for x in [0.0, 0.1, 0.5, 1.0, 3.0] {
            let direct = 1.0 + x * x - x * (1.0_f64 + x * x).sqrt();
            assert!((ducted_fan_thrust_ratio(x).unwrap() - direct).abs() < 1e-12);
        }
        assert_eq!(ducted_fan_thrust_ratio(-0.1), None);
    }

    #[test]
    fn exit_velocity_and_speed_thrust() {
        // T0 = 20 N, ρ = 1.225, A_e = 0.004 m²: V_e0 = √(20/0.0049) = 63.887656 m/s;
        // V0 = 6.3887656 m/s is x = 0.1, so T = 20·0.9095 (equations.md §1).
        let ve = exit_velocity(20.0, 1.225, 0.004).unwrap();
        assert!((ve - (20.0_f64 / 0.0049).sqrt()).abs() < 1e-12);
        let t = thrust_at_forward_speed(20.0, 0.1 * ve, 1.225, 0.004).unwrap();
        assert!((t / 20.0 - 0.9095).abs() < 5e-5);
        assert_eq!(thrust_at_forward_speed(0.0, 5.0, 1.225, 0.004), Some(0.0));
        assert_eq!(exit_velocity(1.0, 0.0, 0.004), None);
    }

    #[test]
    fn density_scaling() {
        // ISA sea level 101325 Pa, 288.15 K: ρ = 1.2250 kg/m³; at 30 °C and 100000 Pa:
        // ρ = 100000/(287.05·303.15) = 1.149176 kg/m³; thrust scales by the ratio.
        let cal = air_density(101_325.0, 288.15).unwrap();
        let test = air_density(100_000.0, 303.15).unwrap();
        assert!((cal - 1.2250).abs() < 1e-4);
        assert!((test - 100_000.0 / (287.05 * 303.15)).abs() < 1e-12);
        let t = density_corrected(10.0, test, cal).unwrap();
        assert!((t - 10.0 * test / cal).abs() < 1e-12);
        assert!(t < 10.0);
        assert_eq!(density_corrected(10.0, -1.0, cal), None);
        assert_eq!(air_density(0.0, 288.15), None);
    }
}
