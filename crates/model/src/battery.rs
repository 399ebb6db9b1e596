//! Eq. (9): the battery, `Ė = P_s − P_m − P_0`, bounded above by `E_max`.
//!
//! Energies are in watt-hours (names end in `_wh`), powers in watts, times in
//! seconds. Over a step in which the net power is constant the clamped
//! solution is exact: `E' = min(E + (P_s − P_m − P_0) Δt / 3600, E_max)`; what
//! the clamp cuts off is harvest lost to a full battery ("wasted").

use crate::SECONDS_PER_HOUR;

/// Eq. (9): net power into the battery `Ė = P_s − P_m − P_0` [W].
/// `solar_power_w` P_s [W], `motor_power_w` P_m [W], `static_power_w` P_0 [W].
pub fn battery_net_power_w(solar_power_w: f64, motor_power_w: f64, static_power_w: f64) -> f64 {
    solar_power_w - motor_power_w - static_power_w
}

/// Result of one battery step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatteryStep {
    /// Energy after the step [Wh], at most `E_max`.
    pub energy_wh: f64,
    /// Energy the clamp at `E_max` discarded during the step [Wh], ≥ 0.
    pub wasted_wh: f64,
}

/// Eq. (9) over a step `duration_s` [s] of constant net power `net_power_w`
/// [W] from `energy_wh` [Wh], clamped at `e_max_wh` [Wh]. The energy may go
/// below zero: feasibility (10e) is the caller's check, not the battery's.
pub fn battery_step(
    energy_wh: f64,
    net_power_w: f64,
    duration_s: f64,
    e_max_wh: f64,
) -> BatteryStep {
    let unclamped = energy_wh + net_power_w * duration_s / SECONDS_PER_HOUR;
    if unclamped > e_max_wh {
        BatteryStep {
            energy_wh: e_max_wh,
            wasted_wh: unclamped - e_max_wh,
        }
    } else {
        BatteryStep {
            energy_wh: unclamped,
            wasted_wh: 0.0,
        }
    }
}

/// Joules to watt-hours: `joules / 3600` [Wh].
pub fn joules_to_wh(joules: f64) -> f64 {
    joules / SECONDS_PER_HOUR
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_flight_without_sun_golden() {
        // 48.5945 W for 120 s = 5831.34 J = 1.61982 Wh drawn from 10 Wh.
        let p = battery_net_power_w(0.0, 44.6945, 3.9);
        let s = battery_step(10.0, p, 120.0, 20.0);
        assert!((s.energy_wh - (10.0 - 48.5945 * 120.0 / 3600.0)).abs() < 1e-12);
        assert!((s.energy_wh - 8.380_18).abs() < 1e-5);
        assert_eq!(s.wasted_wh, 0.0);
    }

    #[test]
    fn clamp_at_e_max_counts_wasted_harvest() {
        // 122.005 − 48.5945 = 73.4105 W for 600 s = 12.2351 Wh; from 15 Wh the
        // battery fills at 20 Wh and 7.2351 Wh are wasted.
        let s = battery_step(15.0, 122.005 - 48.5945, 600.0, 20.0);
        assert_eq!(s.energy_wh, 20.0);
        assert!((s.wasted_wh - 7.235_083).abs() < 1e-5, "{}", s.wasted_wh);
    }

    #[test]
    fn energy_conservation_across_many_steps() {
        // E_end = E_0 + Σ net·dt − wasted, whatever the clamp does.
        let mut e = 10.0;
        let (mut wasted, mut net_sum) = (0.0, 0.0);
        for i in 0..1000 {
            let net = 80.0 * ((i as f64) * 0.01).sin();
            let s = battery_step(e, net, 1.0, 20.0);
            net_sum += net / 3600.0;
            wasted += s.wasted_wh;
            e = s.energy_wh;
            assert!(e <= 20.0);
        }
        assert!((e - (10.0 + net_sum - wasted)).abs() < 1e-9);
    }
}
