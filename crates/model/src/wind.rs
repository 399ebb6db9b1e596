//! Wind in the kinematics: eq. (1) gives the velocity through the air; the
//! velocity over the ground adds the wind vector `w(x, y, z, t)`:
//!
//! ```text
//! ṗ = V (cos θ cos ψ, cos θ sin ψ, sin θ) + w
//! ```
//!
//! The airspeed V, the attitude (θ, ψ, φ), hence the motor power (5)–(8) and
//! the panel incidence of (4), do not depend on the wind: θ̇ = μ and
//! ψ̇ = g tan φ / V hold in the air mass. Conventions (`docs/MODEL.md`): the
//! wind vector is in the local east-north-up frame [m/s] and points where the
//! air goes; a forecast's direction is the meteorological one, the direction
//! the wind blows **from**, in degrees clockwise from true north.

/// The east and north components [m/s] of a wind of `speed_m_s` [m/s]
/// blowing **from** `from_deg` [° clockwise from true north]: the air moves
/// toward `from_deg + 180°`, so `east = −speed · sin(from)` and
/// `north = −speed · cos(from)`. A wind from the north (0°) blows south.
pub fn wind_east_north_from_direction_m_s(speed_m_s: f64, from_deg: f64) -> [f64; 2] {
    let (s, c) = from_deg.to_radians().sin_cos();
    [-speed_m_s * s, -speed_m_s * c]
}

/// The direction a wind of components `east_m_s`, `north_m_s` [m/s] blows
/// from [° clockwise from true north, in [0, 360)]; 0 for calm air.
pub fn wind_from_direction_deg(east_m_s: f64, north_m_s: f64) -> f64 {
    if east_m_s == 0.0 && north_m_s == 0.0 {
        return 0.0;
    }
    (-east_m_s).atan2(-north_m_s).to_degrees().rem_euclid(360.0)
}

/// The ground velocity [m/s, ENU] of the UAV: its air velocity of eq. (1) at
/// airspeed `speed_m_s` [m/s], flight path angle `theta_rad` [rad] and
/// heading `psi_rad` [rad, from east toward north], plus the wind `wind_m_s`
/// [m/s, ENU].
pub fn ground_velocity_m_s(
    speed_m_s: f64,
    theta_rad: f64,
    psi_rad: f64,
    wind_m_s: [f64; 3],
) -> [f64; 3] {
    let (st, ct) = theta_rad.sin_cos();
    let (sp, cp) = psi_rad.sin_cos();
    [
        speed_m_s * ct * cp + wind_m_s[0],
        speed_m_s * ct * sp + wind_m_s[1],
        speed_m_s * st + wind_m_s[2],
    ]
}

/// The headwind and the crosswind [m/s] felt on heading `psi_rad` [rad, from
/// east toward north] in a horizontal wind `(east_m_s, north_m_s)` [m/s]:
/// headwind is the component against the heading (negative for a tailwind),
/// crosswind the component from the left of the heading to its right
/// (positive pushing the UAV to the right).
pub fn headwind_and_crosswind_m_s(psi_rad: f64, east_m_s: f64, north_m_s: f64) -> (f64, f64) {
    let (sp, cp) = psi_rad.sin_cos();
    let along = east_m_s * cp + north_m_s * sp;
    let to_the_left = -east_m_s * sp + north_m_s * cp;
    (-along, -to_the_left)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wind_from_the_north_blows_south_and_from_the_west_blows_east() {
        // From 0°: the air moves toward 180° (south): (0, −10).
        let [e, n] = wind_east_north_from_direction_m_s(10.0, 0.0);
        assert!(e.abs() < 1e-12 && (n + 10.0).abs() < 1e-12);
        // From 270° (west): toward 90° (east): (+10, 0).
        let [e, n] = wind_east_north_from_direction_m_s(10.0, 270.0);
        assert!((e - 10.0).abs() < 1e-12 && n.abs() < 1e-12);
        // From 45° (north-east): toward south-west, each component −10/√2.
        let [e, n] = wind_east_north_from_direction_m_s(10.0, 45.0);
        let c = 10.0 / 2f64.sqrt();
        assert!((e + c).abs() < 1e-12 && (n + c).abs() < 1e-12);
    }

    #[test]
    fn the_from_direction_inverts_the_components() {
        for from in [0.0, 10.0, 90.0, 135.0, 180.0, 225.0, 270.0, 359.0] {
            let [e, n] = wind_east_north_from_direction_m_s(7.0, from);
            let back = wind_from_direction_deg(e, n);
            let d = (back - from).rem_euclid(360.0);
            assert!(d.min(360.0 - d) < 1e-9, "{from} -> {back}");
        }
        assert_eq!(wind_from_direction_deg(0.0, 0.0), 0.0);
    }

    #[test]
    fn head_and_crosswind_golden() {
        // Heading east (ψ = 0) in a wind from the east (blowing west, (−8, 0)): 8 m/s headwind.
        let (h, c) = headwind_and_crosswind_m_s(0.0, -8.0, 0.0);
        assert!((h - 8.0).abs() < 1e-12 && c.abs() < 1e-12);
        // Heading east in a wind blowing south (0, −8): it pushes the UAV to its right.
        let (h, c) = headwind_and_crosswind_m_s(0.0, 0.0, -8.0);
        assert!(h.abs() < 1e-12 && (c - 8.0).abs() < 1e-12);
        // Heading north (ψ = π/2) with the wind blowing north: a tailwind, headwind −8.
        let (h, _) = headwind_and_crosswind_m_s(std::f64::consts::FRAC_PI_2, 0.0, 8.0);
        assert!((h + 8.0).abs() < 1e-12);
    }

    #[test]
    fn ground_velocity_adds_the_wind_to_the_air_velocity() {
        // Level, heading north at 15 m/s, in a 5 m/s wind blowing east: (5, 15, 0).
        let v = ground_velocity_m_s(15.0, 0.0, std::f64::consts::FRAC_PI_2, [5.0, 0.0, 0.0]);
        assert!((v[0] - 5.0).abs() < 1e-12 && (v[1] - 15.0).abs() < 1e-12 && v[2].abs() < 1e-12);
    }
}
