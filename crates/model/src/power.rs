//! Eqs. (5)–(8): the power the motor draws to hold airspeed V at flight path
//! angle θ.
//!
//! Forces along and across the velocity, (6) and (7):
//! `T − D − W sin θ = 0`, `L − W cos θ = 0`, with
//! `D = ½ ρ C_D A_w V²`, `C_D = C_D0 + C_L² / (ε π R_a)` and the lift
//! coefficient of the lift actually needed, `C_L = 2 L / (ρ A_w V²)` with
//! `L = W cos θ` (this is what makes the `cos² θ` of (8); the paper's text
//! writes `C_L = 2W/(ρ A_w V²)`, the level-flight value). Then (5) `P_m = T V / η_m`
//! gives (8):
//!
//! ```text
//! P_m = (½ ρ A_w C_D0 V³ + 2 W² cos²θ / (ε π ρ A_w R_a V) + W V sin θ) / η_m
//! ```
//!
//! (8) is negative on descents steeper than the glide angle
//! (`sin θ < −D/W`, about −4.44° with Table 2); [`NegativeThrustPolicy`] says
//! what to do there. The default floors thrust at zero (see `docs/MODEL.md`).

/// The airframe and propulsion parameters of Table 2 that eq. (8) needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airframe {
    /// Motor/propeller efficiency η_m [1], in (0, 1].
    pub motor_efficiency: f64,
    /// Wing area A_w [m²].
    pub wing_area_m2: f64,
    /// Weight W (gravity force on the UAV) [N].
    pub weight_n: f64,
    /// Airspeed V [m/s].
    pub speed_m_s: f64,
    /// Parasitic drag coefficient C_D0 [1].
    pub parasitic_drag_coefficient: f64,
    /// Wing aspect ratio R_a [1].
    pub aspect_ratio: f64,
    /// Oswald efficiency factor ε [1].
    pub oswald_efficiency: f64,
    /// Air density ρ [kg/m³].
    pub air_density_kg_m3: f64,
}

/// What the motor does where eq. (8) would be negative (steep descent).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NegativeThrustPolicy {
    /// Thrust cannot be negative: `T = max(0, D + W sin θ)`, so `P_m ≥ 0`; the
    /// excess potential energy is dissipated (airbrakes / windmilling without
    /// regeneration). Conservative: never credits energy the aircraft cannot store.
    #[default]
    FloorAtZero,
    /// Eq. (8) exactly as written: a negative `P_m` charges the battery, as if
    /// the propeller regenerated with efficiency `1/η_m`.
    AsWritten,
}

/// Lift needed by eq. (7), `L = W cos θ` [N]. `weight_n` [N], `theta_rad` [rad].
pub fn lift_force_n(weight_n: f64, theta_rad: f64) -> f64 {
    weight_n * theta_rad.cos()
}

/// Lift coefficient `C_L = 2 L / (ρ A_w V²)` [1]. `lift_n` [N], `air_density_kg_m3`
/// [kg/m³], `wing_area_m2` [m²], `speed_m_s` [m/s].
pub fn lift_coefficient(
    lift_n: f64,
    air_density_kg_m3: f64,
    wing_area_m2: f64,
    speed_m_s: f64,
) -> f64 {
    2.0 * lift_n / (air_density_kg_m3 * wing_area_m2 * speed_m_s * speed_m_s)
}

/// Drag coefficient `C_D = C_D0 + C_L² / (ε π R_a)` [1] (drag polar, section 3.4).
pub fn drag_coefficient(
    parasitic_drag_coefficient: f64,
    lift_coefficient: f64,
    oswald_efficiency: f64,
    aspect_ratio: f64,
) -> f64 {
    parasitic_drag_coefficient
        + lift_coefficient * lift_coefficient
            / (oswald_efficiency * std::f64::consts::PI * aspect_ratio)
}

/// Drag force `D = ½ ρ C_D A_w V²` [N]. `air_density_kg_m3` [kg/m³],
/// `drag_coefficient` [1], `wing_area_m2` [m²], `speed_m_s` [m/s].
pub fn drag_force_n(
    air_density_kg_m3: f64,
    drag_coefficient: f64,
    wing_area_m2: f64,
    speed_m_s: f64,
) -> f64 {
    0.5 * air_density_kg_m3 * drag_coefficient * wing_area_m2 * speed_m_s * speed_m_s
}

/// Eq. (6): thrust `T = D + W sin θ` [N] (may be negative). `drag_n` [N],
/// `weight_n` [N], `theta_rad` [rad].
pub fn thrust_force_n(drag_n: f64, weight_n: f64, theta_rad: f64) -> f64 {
    drag_n + weight_n * theta_rad.sin()
}

/// Eq. (5): motor power `P_m = T V / η_m` [W]. `thrust_n` [N], `speed_m_s`
/// [m/s], `motor_efficiency` η_m [1].
pub fn motor_power_from_thrust_w(thrust_n: f64, speed_m_s: f64, motor_efficiency: f64) -> f64 {
    thrust_n * speed_m_s / motor_efficiency
}

/// Eq. (8) exactly as written: motor power [W] at flight path angle
/// `theta_rad` [rad]; negative on steep descents.
pub fn motor_power_as_written_w(airframe: &Airframe, theta_rad: f64) -> f64 {
    let (sin_t, cos_t) = theta_rad.sin_cos();
    motor_power_as_written_from_sin_cos_w(airframe, sin_t, cos_t)
}

/// Eq. (8) exactly as written, from `sin θ` and `cos θ` [1] of the flight path
/// angle (for integrators that carry them): motor power [W].
pub fn motor_power_as_written_from_sin_cos_w(airframe: &Airframe, sin_t: f64, cos_t: f64) -> f64 {
    MotorPowerTerms::of(airframe).as_written_w(sin_t, cos_t)
}

/// The factors of eq. (8) that depend on the airframe alone, for an integrator
/// that evaluates (8) at many θ: each is the product the formula's left-to-right
/// evaluation forms before θ enters, so [`MotorPowerTerms::as_written_w`] gives
/// the same bits as evaluating (8) in full.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorPowerTerms {
    /// `½ ρ A_w C_D0 V³` [W].
    parasitic_w: f64,
    /// `2 W²` [N²].
    twice_weight_squared_n2: f64,
    /// `ε π ρ A_w R_a V` [kg/s].
    induced_denominator_kg_s: f64,
    /// `W V` [W].
    weight_times_speed_w: f64,
    /// η_m [1].
    motor_efficiency: f64,
}

impl MotorPowerTerms {
    /// The factors of eq. (8) for `airframe`.
    pub fn of(airframe: &Airframe) -> Self {
        let a = airframe;
        let v = a.speed_m_s;
        MotorPowerTerms {
            parasitic_w: 0.5
                * a.air_density_kg_m3
                * a.wing_area_m2
                * a.parasitic_drag_coefficient
                * v
                * v
                * v,
            twice_weight_squared_n2: 2.0 * a.weight_n * a.weight_n,
            induced_denominator_kg_s: a.oswald_efficiency
                * std::f64::consts::PI
                * a.air_density_kg_m3
                * a.wing_area_m2
                * a.aspect_ratio
                * v,
            weight_times_speed_w: a.weight_n * v,
            motor_efficiency: a.motor_efficiency,
        }
    }

    /// Eq. (8) exactly as written from `sin θ` and `cos θ` [1]: motor power [W]
    /// (negative on descents steeper than the glide angle).
    #[inline]
    pub fn as_written_w(&self, sin_t: f64, cos_t: f64) -> f64 {
        let induced = self.twice_weight_squared_n2 * cos_t * cos_t / self.induced_denominator_kg_s;
        let climb = self.weight_times_speed_w * sin_t;
        (self.parasitic_w + induced + climb) / self.motor_efficiency
    }

    /// Motor power [W] from `sin θ` and `cos θ` [1] under `policy`: eq. (8),
    /// floored at zero unless `AsWritten`.
    #[inline]
    pub fn motor_power_w(&self, sin_t: f64, cos_t: f64, policy: NegativeThrustPolicy) -> f64 {
        let p = self.as_written_w(sin_t, cos_t);
        match policy {
            NegativeThrustPolicy::AsWritten => p,
            NegativeThrustPolicy::FloorAtZero => p.max(0.0),
        }
    }
}

/// Motor power [W] at flight path angle `theta_rad` [rad] under a
/// [`NegativeThrustPolicy`]: eq. (8), floored at zero unless `AsWritten`.
pub fn motor_power_w(airframe: &Airframe, theta_rad: f64, policy: NegativeThrustPolicy) -> f64 {
    let (sin_t, cos_t) = theta_rad.sin_cos();
    motor_power_from_sin_cos_w(airframe, sin_t, cos_t, policy)
}

/// [`motor_power_w`] from `sin θ` and `cos θ` [1]: motor power [W].
pub fn motor_power_from_sin_cos_w(
    airframe: &Airframe,
    sin_t: f64,
    cos_t: f64,
    policy: NegativeThrustPolicy,
) -> f64 {
    MotorPowerTerms::of(airframe).motor_power_w(sin_t, cos_t, policy)
}

/// The flight path angle [rad] at which eq. (8) crosses zero (the glide angle
/// at constant V: `sin θ = −D(θ)/W`), found by bisection on [−π/2, 0].
pub fn glide_angle_rad(airframe: &Airframe) -> f64 {
    let (mut lo, mut hi) = (-std::f64::consts::FRAC_PI_2, 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if motor_power_as_written_w(airframe, mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 2 of the paper.
    pub(crate) fn table2() -> Airframe {
        Airframe {
            motor_efficiency: 0.65,
            wing_area_m2: 0.787,
            weight_n: 25.0,
            speed_m_s: 15.0,
            parasitic_drag_coefficient: 0.011,
            aspect_ratio: 3.2,
            oswald_efficiency: 0.8,
            air_density_kg_m3: 1.29,
        }
    }

    #[test]
    fn motor_power_level_flight_golden() {
        // Parasitic: ½·1.29·0.787·0.011·15³ = 0.5076·0.011·3375 = 18.8452 W.
        // Induced:   2·25²/(0.8·π·1.29·0.787·3.2·15) = 1250/122.474 = 10.2062 W.
        // (18.8452 + 10.2062)/0.65 = 44.6945 W.
        let p = motor_power_as_written_w(&table2(), 0.0);
        assert!((p - 44.6945).abs() < 5e-5, "{p}");
    }

    #[test]
    fn motor_power_climb_and_descent_golden() {
        // ±2°: induced·cos²2° = 10.2062·0.998782 = 10.1938; W V sin 2° = 375·0.0348995 = 13.0873.
        // (18.8452 + 10.1938 + 13.0873)/0.65 = 64.8097; (18.8452 + 10.1938 − 13.0873)/0.65 = 24.5410.
        let a = table2();
        assert!((motor_power_as_written_w(&a, 2f64.to_radians()) - 64.8097).abs() < 5e-5);
        assert!((motor_power_as_written_w(&a, -2f64.to_radians()) - 24.5410).abs() < 5e-5);
    }

    #[test]
    fn closed_form_eq8_equals_the_force_chain_of_eqs5_to_7() {
        let a = table2();
        for deg in [-10.0f64, -4.0, -1.0, 0.0, 0.5, 3.0, 10.0] {
            let th = deg.to_radians();
            let cl = lift_coefficient(
                lift_force_n(a.weight_n, th),
                a.air_density_kg_m3,
                a.wing_area_m2,
                a.speed_m_s,
            );
            let cd = drag_coefficient(
                a.parasitic_drag_coefficient,
                cl,
                a.oswald_efficiency,
                a.aspect_ratio,
            );
            let d = drag_force_n(a.air_density_kg_m3, cd, a.wing_area_m2, a.speed_m_s);
            let t = thrust_force_n(d, a.weight_n, th);
            let p = motor_power_from_thrust_w(t, a.speed_m_s, a.motor_efficiency);
            assert!(
                (p - motor_power_as_written_w(&a, th)).abs() < 1e-9,
                "{deg}°"
            );
        }
    }

    #[test]
    fn negative_power_policy_floors_only_steep_descents() {
        // Glide angle: D(0) = 44.6945·0.65/15 = 1.93676 N, sin θ ≈ −1.93676/25 ⇒ θ ≈ −4.44°.
        let a = table2();
        let g = glide_angle_rad(&a).to_degrees();
        assert!((g + 4.44).abs() < 0.01, "{g}");
        let steep = (-6f64).to_radians();
        assert!(motor_power_as_written_w(&a, steep) < 0.0);
        assert_eq!(
            motor_power_w(&a, steep, NegativeThrustPolicy::FloorAtZero),
            0.0
        );
        assert!(motor_power_w(&a, steep, NegativeThrustPolicy::AsWritten) < 0.0);
        let shallow = (-2f64).to_radians();
        assert_eq!(
            motor_power_w(&a, shallow, NegativeThrustPolicy::FloorAtZero),
            motor_power_as_written_w(&a, shallow)
        );
    }

    /// Eq. (8) written out term by term, every product in the order of the
    /// formula in the module's overview.
    fn eq8_term_by_term_w(a: &Airframe, sin_t: f64, cos_t: f64) -> f64 {
        let v = a.speed_m_s;
        let parasitic =
            0.5 * a.air_density_kg_m3 * a.wing_area_m2 * a.parasitic_drag_coefficient * v * v * v;
        let induced = 2.0 * a.weight_n * a.weight_n * cos_t * cos_t
            / (a.oswald_efficiency
                * std::f64::consts::PI
                * a.air_density_kg_m3
                * a.wing_area_m2
                * a.aspect_ratio
                * v);
        let climb = a.weight_n * v * sin_t;
        (parasitic + induced + climb) / a.motor_efficiency
    }

    proptest::proptest! {
        /// The integrators evaluate (8) from factors computed once per airframe;
        /// the tours are proofs only if that is the formula itself, to the bit.
        #[test]
        fn eq8_from_its_airframe_factors_has_the_bits_of_the_formula(
            motor_efficiency in 0.05f64..1.0,
            wing_area_m2 in 0.1f64..20.0,
            weight_n in 1.0f64..2000.0,
            speed_m_s in 3.0f64..60.0,
            parasitic_drag_coefficient in 0.001f64..0.1,
            aspect_ratio in 2.0f64..40.0,
            oswald_efficiency in 0.3f64..1.0,
            air_density_kg_m3 in 0.3f64..1.4,
            theta_rad in -1.5f64..1.5,
        ) {
            let a = Airframe {
                motor_efficiency,
                wing_area_m2,
                weight_n,
                speed_m_s,
                parasitic_drag_coefficient,
                aspect_ratio,
                oswald_efficiency,
                air_density_kg_m3,
            };
            let (sin_t, cos_t) = theta_rad.sin_cos();
            let written = eq8_term_by_term_w(&a, sin_t, cos_t);
            let terms = MotorPowerTerms::of(&a);
            proptest::prop_assert_eq!(terms.as_written_w(sin_t, cos_t).to_bits(), written.to_bits());
            proptest::prop_assert_eq!(
                terms.motor_power_w(sin_t, cos_t, NegativeThrustPolicy::FloorAtZero).to_bits(),
                written.max(0.0).to_bits()
            );
            proptest::prop_assert_eq!(
                motor_power_w(&a, theta_rad, NegativeThrustPolicy::AsWritten).to_bits(),
                written.to_bits()
            );
        }
    }
}
