//! The constant and the layered wind.

use super::WindField;
use crate::WorldError;

/// One wind everywhere and always.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantWind {
    /// East component [m/s].
    pub east_m_s: f64,
    /// North component [m/s].
    pub north_m_s: f64,
}

impl WindField for ConstantWind {
    fn wind_enu_m_s(&self, _x_m: f64, _y_m: f64, _z_m: f64, _t_s: f64) -> [f64; 3] {
        [self.east_m_s, self.north_m_s, 0.0]
    }
    fn max_speed_m_s(&self) -> f64 {
        self.east_m_s.hypot(self.north_m_s)
    }
    fn is_uniform(&self) -> bool {
        true
    }
    fn max_up_speed_m_s(&self) -> f64 {
        0.0
    }
}

/// One layer of a [`LayeredWind`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindLayer {
    /// Altitude above sea level [m].
    pub altitude_m: f64,
    /// East component [m/s].
    pub east_m_s: f64,
    /// North component [m/s].
    pub north_m_s: f64,
}

/// A horizontal wind that depends on the altitude only: the east and north
/// components are linear in altitude between consecutive layers and held
/// beyond the lowest and the highest layer.
#[derive(Debug, Clone, PartialEq)]
pub struct LayeredWind {
    layers: Vec<WindLayer>,
    max_speed_m_s: f64,
}

impl LayeredWind {
    /// A profile from layers given in any order; at least one, finite, with
    /// distinct altitudes.
    pub fn new(mut layers: Vec<WindLayer>) -> Result<LayeredWind, WorldError> {
        if layers.is_empty() {
            return Err(WorldError::InvalidParameter {
                name: "wind.layers",
                value: 0.0,
                allowed: "at least one layer { altitude_m, speed_m_s, from_deg }",
            });
        }
        if let Some(l) = layers.iter().find(|l| {
            !(l.altitude_m.is_finite() && l.east_m_s.is_finite() && l.north_m_s.is_finite())
        }) {
            return Err(WorldError::InvalidParameter {
                name: "wind.layers.altitude_m",
                value: l.altitude_m,
                allowed: "finite altitudes and wind components",
            });
        }
        layers.sort_by(|a, b| a.altitude_m.total_cmp(&b.altitude_m));
        if let Some(w) = layers
            .windows(2)
            .find(|w| w[0].altitude_m == w[1].altitude_m)
        {
            return Err(WorldError::InvalidParameter {
                name: "wind.layers.altitude_m",
                value: w[0].altitude_m,
                allowed: "each altitude once",
            });
        }
        // The speed is convex along a segment of (u, v), so its largest value is at a layer.
        let max_speed_m_s = layers
            .iter()
            .map(|l| l.east_m_s.hypot(l.north_m_s))
            .fold(0.0, f64::max);
        Ok(LayeredWind {
            layers,
            max_speed_m_s,
        })
    }

    /// The layers, lowest first.
    pub fn layers(&self) -> &[WindLayer] {
        &self.layers
    }

    /// The wind `[east, north]` [m/s] at altitude `z_m` [m].
    pub fn east_north_at_m_s(&self, z_m: f64) -> [f64; 2] {
        let l = &self.layers;
        let i = l.partition_point(|layer| layer.altitude_m <= z_m);
        if i == 0 {
            return [l[0].east_m_s, l[0].north_m_s];
        }
        if i == l.len() {
            let last = l[l.len() - 1];
            return [last.east_m_s, last.north_m_s];
        }
        let (a, b) = (l[i - 1], l[i]);
        let f = (z_m - a.altitude_m) / (b.altitude_m - a.altitude_m);
        [
            a.east_m_s + f * (b.east_m_s - a.east_m_s),
            a.north_m_s + f * (b.north_m_s - a.north_m_s),
        ]
    }
}

impl WindField for LayeredWind {
    fn wind_enu_m_s(&self, _x_m: f64, _y_m: f64, z_m: f64, _t_s: f64) -> [f64; 3] {
        let [e, n] = self.east_north_at_m_s(z_m);
        [e, n, 0.0]
    }
    fn max_speed_m_s(&self) -> f64 {
        self.max_speed_m_s
    }
    fn is_uniform(&self) -> bool {
        self.layers.len() == 1
    }
    fn max_up_speed_m_s(&self) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layer(altitude_m: f64, east_m_s: f64, north_m_s: f64) -> WindLayer {
        WindLayer {
            altitude_m,
            east_m_s,
            north_m_s,
        }
    }

    #[test]
    fn a_layered_wind_interpolates_the_components_not_the_angles() {
        // 1000 m: 10 m/s blowing east; 2000 m: 10 m/s blowing north. Halfway, the components
        // give (5, 5), 7.07 m/s toward the north-east; interpolating speed and angle would give
        // 10 m/s.
        let w = LayeredWind::new(vec![layer(2000.0, 0.0, 10.0), layer(1000.0, 10.0, 0.0)]).unwrap();
        let [e, n] = w.east_north_at_m_s(1500.0);
        assert!((e - 5.0).abs() < 1e-12 && (n - 5.0).abs() < 1e-12);
        // Held beyond the ends.
        assert_eq!(w.east_north_at_m_s(0.0), [10.0, 0.0]);
        assert_eq!(w.east_north_at_m_s(9000.0), [0.0, 10.0]);
        // At a layer, that layer.
        assert_eq!(w.east_north_at_m_s(2000.0), [0.0, 10.0]);
        assert_eq!(w.max_speed_m_s(), 10.0);
    }

    #[test]
    fn a_profile_needs_layers_at_distinct_finite_altitudes() {
        assert!(LayeredWind::new(vec![]).is_err());
        assert!(LayeredWind::new(vec![layer(f64::NAN, 1.0, 1.0)]).is_err());
        assert!(LayeredWind::new(vec![layer(10.0, 1.0, 1.0), layer(10.0, 2.0, 1.0)]).is_err());
    }

    /// The trees' energy proof takes the climb from `max_up_speed_m_s`: it must
    /// bound the up component everywhere (both fields are horizontal).
    #[test]
    fn the_wind_never_rises_faster_than_its_stated_bound() {
        let layered =
            LayeredWind::new(vec![layer(1000.0, 10.0, 0.0), layer(2000.0, -3.0, 7.0)]).unwrap();
        let constant = ConstantWind {
            east_m_s: 4.0,
            north_m_s: -3.0,
        };
        let fields: [&dyn WindField; 2] = [&layered, &constant];
        for field in fields {
            for z in [-100.0, 0.0, 999.0, 1500.0, 2000.0, 9000.0] {
                let w = field.wind_enu_m_s(123.0, -456.0, z, 789.0);
                assert!(w[2] <= field.max_up_speed_m_s(), "{field:?} at {z} m");
                assert!(w[0].hypot(w[1]).hypot(w[2]) <= field.max_speed_m_s() + 1e-12);
            }
        }
    }
}
