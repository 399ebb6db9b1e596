//! The proof that an edge runs out of energy before it is flown
//! (`energy_floor::edge_certainly_runs_out_of_energy`), against flying the edge.

mod common;

use rand::{Rng, SeedableRng};
use solar_uav_model::harvest::CloudLayer;
use solar_uav_model::kinematics::State;
use solar_uav_model::power::NegativeThrustPolicy;
use solar_uav_plan::energy_floor::edge_certainly_runs_out_of_energy;
use solar_uav_plan::flight::{fly_tree_edge, EdgeStart, Environment, FlightModel};
use solar_uav_world::weather::ConstantWind;

/// Flat ground at 0 m (clear above 107.5 m); shade everywhere x < 0.
struct HalfShade;

impl Environment for HalfShade {
    fn is_clear(&self, _x: f64, _y: f64, z: f64) -> bool {
        z >= 107.5
    }
    fn is_lit(&self, x: f64, _y: f64, _z: f64, _t: f64) -> bool {
        x >= 0.0
    }
}

/// The models the edges are flown in: a low morning sun, noon and a low
/// evening sun; a cloud layer over the flight band (300–1200 m) or none; both
/// negative-thrust policies; still air or a wind.
fn models() -> Vec<FlightModel> {
    let mut out = Vec::new();
    for (i, start) in [
        "2021-01-01T06:00:00+11:00",
        "2021-01-01T13:00:00+11:00",
        "2021-01-01T18:30:00+11:00",
    ]
    .iter()
    .enumerate()
    {
        for variant in 0..3 {
            let mut m = common::flight_model(start, 3.0);
            if variant != 1 {
                m.physics.clouds = Some(CloudLayer {
                    z_low_m: 300.0,
                    z_up_m: 1200.0,
                    beta_c_per_m: 0.01,
                });
            }
            if variant == 1 || i == 2 {
                m.physics.negative_thrust = NegativeThrustPolicy::AsWritten;
            }
            if variant == 2 {
                m.wind = Some(std::sync::Arc::new(ConstantWind {
                    east_m_s: 4.0,
                    north_m_s: -3.0,
                }));
            }
            out.push(m);
        }
    }
    out
}

/// Every edge the proof says runs out of energy is refused when flown, on
/// 18 000 seeded random edges (random start, control, θ, time in the first two
/// hours; one in three leaving the shade, ending up to 0.03 Wh above the
/// floor) whose start energy is set so that the flown edge ends within
/// −0.3..0.3 Wh of the floor (found by flying it first from 10 Wh with no
/// floor: below E_max the battery is a shift of its start); and the proof is
/// of use, proving most of the edges under a cloud layer that end at least
/// 0.1 Wh under the floor (in a clear sky the panels' harvest, which the bound
/// takes at its most wherever no shade is certified, is large).
#[test]
fn an_edge_proven_to_run_out_of_energy_is_refused_when_flown() {
    let floor_wh = 0.2;
    let delta_s = 120.0;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let (mut proven, mut well_below, mut well_below_proven) = (0, 0, 0);
    let env = HalfShade;
    for m in models() {
        for n in 0..2000 {
            // One edge in three leaves the shade eastward, to end just above the floor
            // on the harvest of its lit part, which the bound must count.
            let leaving_shade = n % 3 == 0;
            let state = State {
                x_m: if leaving_shade {
                    rng.random_range(-900.0..-20.0)
                } else {
                    rng.random_range(-2500.0..2500.0)
                },
                y_m: rng.random_range(-2000.0..2000.0),
                z_m: rng.random_range(150.0..1500.0),
                theta_rad: rng.random_range(-10.0f64..10.0).to_radians(),
                psi_rad: if leaving_shade {
                    rng.random_range(-0.4..0.4)
                } else {
                    rng.random_range(-3.2..3.2)
                },
            };
            let control = m.controls[rng.random_range(0..m.controls.len())];
            let t_s = rng.random_range(0.0..7200.0);
            let probe = EdgeStart {
                state,
                energy_wh: 10.0,
                t_s,
            };
            let flown = fly_tree_edge(&m, &env, &probe, &control, delta_s, -1e9, None, None);
            if flown.violation.is_some() {
                continue; // pitch bound or ground: refused whatever the energy
            }
            let drop_wh = 10.0 - flown.energy_wh;
            let margin_wh = if leaving_shade {
                rng.random_range(0.0..0.03)
            } else {
                rng.random_range(-0.3..0.3)
            };
            let start = EdgeStart {
                energy_wh: floor_wh + drop_wh + margin_wh,
                ..probe
            };
            let says = edge_certainly_runs_out_of_energy(&m, &start, &control, delta_s, floor_wh);
            let e = fly_tree_edge(&m, &env, &start, &control, delta_s, floor_wh, None, None);
            if says {
                proven += 1;
                assert!(
                    e.violation.is_some(),
                    "proven to run out, but flown valid: {start:?} {control:?}, ends at {} Wh",
                    e.energy_wh
                );
            }
            // Under a cloud layer the harvest is small, so the bound is close.
            if margin_wh < -0.1 && m.physics.clouds.is_some() {
                well_below += 1;
                well_below_proven += usize::from(says);
            }
        }
    }
    assert!(proven > 1500, "{proven} proofs");
    assert!(
        well_below_proven * 2 > well_below,
        "{well_below_proven} of {well_below} edges 0.1 Wh under the floor proven"
    );
}
