//! Eq. (4): the power of the solar panels,
//! `P_s = η_s A_s G l cos λ · c(z)`, with the cloud factor
//!
//! ```text
//! c(z) = 1                            z > Z_up
//!        exp(−β_c (Z_up − z))         Z_low ≤ z ≤ Z_up
//!        exp(−β_c (Z_up − Z_low))     z < Z_low
//! ```
//!
//! `β_c` is per metre (the model of the paper's reference [23]), so with
//! Table 2 the factor is e⁻¹ 100 m below the cloud top and e⁻⁴⁵ ≈ 0 under the
//! cloud base. `l` is the line of sight to the sun (terrain shadow, computed
//! in the world layer), `λ` the incidence angle between the sun and the panel
//! normal. Negative `cos λ` (sun behind the panel) and a sun at or below the
//! horizon give zero.
//!
//! Panel normal: the body's up axis. In ENU, with the body rotated by heading
//! ψ (about up, from east toward north), then pitch θ (nose up), then bank φ
//! (about the forward axis, φ > 0 dipping the wing on the inside of a
//! ψ-increasing turn):
//!
//! ```text
//! forward f = [cos θ cos ψ, cos θ sin ψ, sin θ]
//! left    l = [−sin ψ, cos ψ, 0]
//! up₀       = [−sin θ cos ψ, −sin θ sin ψ, cos θ]      (pitching up tilts it backward)
//! n         = cos φ · up₀ + sin φ · l                  (banking tilts it into the turn)
//! ```
//!
//! This is the paper's `cos λ = z_bᵀ R_x(φ) R_y(θ) R_z(ψ) V_s` with each rotation
//! taken in the sense that makes the stated tilts true (`docs/MODEL.md`).

/// Cloud layer of eq. (4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudLayer {
    /// Cloud base Z_low [m above sea level].
    pub z_low_m: f64,
    /// Cloud top Z_up [m above sea level].
    pub z_up_m: f64,
    /// Absorption coefficient β_c [1/m].
    pub beta_c_per_m: f64,
}

/// Cloud factor of eq. (4) [1] at altitude `z_m` [m]; `None` (no clouds) gives 1.
pub fn cloud_attenuation_factor(z_m: f64, clouds: Option<&CloudLayer>) -> f64 {
    match clouds {
        None => 1.0,
        Some(c) => {
            let depth_m = (c.z_up_m - z_m.max(c.z_low_m)).max(0.0);
            (-c.beta_c_per_m * depth_m).exp()
        }
    }
}

/// Unit normal of the solar panels (the body's up axis) in ENU for flight
/// path angle `theta_rad`, heading `psi_rad` and bank `phi_rad` [rad].
pub fn panel_normal_enu(theta_rad: f64, psi_rad: f64, phi_rad: f64) -> [f64; 3] {
    panel_normal_enu_from_sin_cos(theta_rad.sin_cos(), psi_rad.sin_cos(), phi_rad.sin_cos())
}

/// [`panel_normal_enu`] from the `(sin, cos)` pairs [1] of θ, ψ and φ (for
/// integrators that carry them): the panel's unit normal in ENU [1].
pub fn panel_normal_enu_from_sin_cos(
    (st, ct): (f64, f64),
    (sp, cp): (f64, f64),
    (sf, cf): (f64, f64),
) -> [f64; 3] {
    [
        cf * (-st * cp) + sf * (-sp),
        cf * (-st * sp) + sf * cp,
        cf * ct,
    ]
}

/// `cos λ` [1]: cosine of the incidence angle between the panel normal and
/// the unit vector toward the sun (both ENU, unit length). May be negative.
pub fn cosine_of_incidence(panel_normal_enu: &[f64; 3], sun_unit_vector_enu: &[f64; 3]) -> f64 {
    panel_normal_enu[0] * sun_unit_vector_enu[0]
        + panel_normal_enu[1] * sun_unit_vector_enu[1]
        + panel_normal_enu[2] * sun_unit_vector_enu[2]
}

/// Best harvest `η_s A_s G` [W]: panels facing the sun above the clouds.
/// `panel_efficiency` η_s [1], `panel_area_m2` A_s [m²], `irradiance_w_m2` G [W/m²].
pub fn peak_solar_power_w(panel_efficiency: f64, panel_area_m2: f64, irradiance_w_m2: f64) -> f64 {
    panel_efficiency * panel_area_m2 * irradiance_w_m2
}

/// Eq. (4): solar power [W] from the peak power `η_s A_s G` [W], the line of
/// sight `lit` (l), `cos_incidence` (cos λ), `cloud_factor` [1] and the sun's
/// geometric `sun_elevation_deg` [deg]. Zero when the sun is at or below the
/// horizon, hidden by terrain, or behind the panel.
pub fn solar_power_w(
    peak_solar_power_w: f64,
    lit: bool,
    cos_incidence: f64,
    cloud_factor: f64,
    sun_elevation_deg: f64,
) -> f64 {
    if !lit || sun_elevation_deg <= 0.0 || cos_incidence <= 0.0 {
        0.0
    } else {
        peak_solar_power_w * cos_incidence * cloud_factor
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::forward_unit_vector_enu;
    use crate::sun::sun_unit_vector_enu;

    fn paper_clouds() -> CloudLayer {
        CloudLayer {
            z_low_m: 3500.0,
            z_up_m: 8000.0,
            beta_c_per_m: 0.01,
        }
    }

    #[test]
    fn peak_power_golden() {
        // 0.17 · 0.525 · 1367 = 122.00475 W.
        assert!((peak_solar_power_w(0.17, 0.525, 1367.0) - 122.005).abs() < 1e-3);
    }

    #[test]
    fn cloud_factor_golden() {
        let c = paper_clouds();
        assert_eq!(cloud_attenuation_factor(8500.0, Some(&c)), 1.0);
        // 100 m below the top: e^(−1) = 0.367879; 300 m: e^(−3) = 0.049787.
        assert!((cloud_attenuation_factor(7900.0, Some(&c)) - 0.367_879).abs() < 1e-6);
        assert!((cloud_attenuation_factor(7700.0, Some(&c)) - 0.049_787).abs() < 1e-6);
        // Below the base: constant e^(−45).
        let below = cloud_attenuation_factor(1000.0, Some(&c));
        assert_eq!(below, cloud_attenuation_factor(3500.0, Some(&c)));
        assert!((below - (-45f64).exp()).abs() < 1e-30);
        assert_eq!(cloud_attenuation_factor(1000.0, None), 1.0);
    }

    #[test]
    fn level_wings_face_straight_up() {
        let n = panel_normal_enu(0.0, 0.7, 0.0);
        assert!((n[2] - 1.0).abs() < 1e-15 && n[0].abs() < 1e-15 && n[1].abs() < 1e-15);
    }

    #[test]
    fn pitching_up_tilts_the_panel_backward() {
        // Heading east, θ = +10°: the normal leans west (−x) by 10°.
        let n = panel_normal_enu(10f64.to_radians(), 0.0, 0.0);
        assert!((n[0] + 10f64.to_radians().sin()).abs() < 1e-15 && n[1].abs() < 1e-15);
    }

    #[test]
    fn banking_tilts_the_panel_into_the_turn() {
        // Heading east, φ = +5° turns toward increasing ψ (north, left): the normal leans north.
        let n = panel_normal_enu(0.0, 0.0, 5f64.to_radians());
        assert!((n[1] - 5f64.to_radians().sin()).abs() < 1e-15 && n[0].abs() < 1e-15);
        // And the turn itself goes north: ψ̇ > 0 moves the velocity toward +y.
        assert!(crate::kinematics::heading_rate_rad_s(5f64.to_radians(), 15.0) > 0.0);
    }

    #[test]
    fn panel_normal_is_a_unit_vector_orthogonal_to_the_velocity() {
        for &(t, p, f) in &[(0.1, 1.0, 0.05), (-0.2, -2.0, -0.08), (0.0, 3.0, 0.087)] {
            let n = panel_normal_enu(t, p, f);
            let v = forward_unit_vector_enu(t, p);
            let dot: f64 = (0..3).map(|i| n[i] * v[i]).sum();
            let len: f64 = n.iter().map(|c| c * c).sum::<f64>().sqrt();
            assert!(dot.abs() < 1e-15 && (len - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn sydney_1300_level_flight_incidence_golden() {
        // Sun at elevation 79.12°: level flight sees cos λ = sin(79.12°) = 0.98202 (NOTES ≈ 0.98).
        let s = sun_unit_vector_enu(358.334, 79.12);
        let c = cosine_of_incidence(&panel_normal_enu(0.0, 1.3, 0.0), &s);
        assert!((c - 0.982_02).abs() < 1e-5, "{c}");
        // Pitching up 2° while flying north (ψ = 90°) leans the panel south, away from the
        // northern sun: cos λ = cos(90° − 79.12° + 2°) = cos 12.88° = 0.97484.
        let c2 = cosine_of_incidence(
            &panel_normal_enu(2f64.to_radians(), 90f64.to_radians(), 0.0),
            &sun_unit_vector_enu(0.0, 79.12),
        );
        assert!((c2 - 12.88f64.to_radians().cos()).abs() < 1e-9);
    }

    #[test]
    fn solar_power_zero_cases() {
        assert_eq!(solar_power_w(122.0, false, 0.9, 1.0, 40.0), 0.0);
        assert_eq!(solar_power_w(122.0, true, -0.1, 1.0, 40.0), 0.0);
        assert_eq!(solar_power_w(122.0, true, 0.9, 1.0, -1.0), 0.0);
        assert!((solar_power_w(122.0, true, 0.5, 0.5, 40.0) - 30.5).abs() < 1e-12);
    }
}
