//! The built-in scenario: the paper's Table 2 and section 5 settings over a
//! deterministic synthetic mountain range. `docs/MODEL.md` ("The built-in
//! scenario") says how the range, the depot and the sites were chosen.

use crate::scenario::*;

impl Scenario {
    /// The built-in paper scenario.
    pub fn paper() -> Scenario {
        Scenario {
            place: Place {
                latitude_deg: -33.87,
                longitude_deg: 151.21,
                utc_offset_h: 11.0,
            },
            time: StartTime {
                start_local: "2021-01-01T13:00:00".to_string(),
            },
            aircraft: Aircraft {
                motor_efficiency: 0.65,
                panel_efficiency: 0.17,
                wing_area_m2: 0.787,
                panel_area_m2: 0.525,
                weight_n: 25.0,
                static_power_w: 3.9,
                speed_m_s: 15.0,
                parasitic_drag_coefficient: 0.011,
                aspect_ratio: 3.2,
                oswald_efficiency: 0.8,
                air_density_kg_m3: 1.29,
                pitch_rate_max_deg_per_min: 1.0,
                bank_max_deg: 5.0,
                n_mu: 2,
                n_phi: 2,
                theta_max_deg: crate::defaults::THETA_MAX_DEG,
                negative_thrust: NegativeThrust::FloorAtZero,
            },
            energy: Energy {
                e_max_wh: 20.0,
                e0_wh: 10.0,
                reserve_wh: 0.0,
                irradiance_w_m2: 1367.0,
            },
            clouds: Clouds {
                enabled: true,
                z_low_m: 3500.0,
                z_up_m: 8000.0,
                beta_c_per_m: 0.01,
                source: CloudSource::Layer,
                paths: vec![],
            },
            wind: Wind::default(),
            mission: Mission {
                safety_distance_m: 100.0,
                ceiling_m: 8000.0,
                initial_psi_deg: InitialHeading::TowardFirstSite,
                initial_theta_deg: 0.0,
                visiting_order: VisitingOrder::Tsp,
                depot: Point::xyz(DEPOT_X_M, DEPOT_Y_M, 7_850.0),
            },
            neighbourhood: NeighbourhoodSpec {
                shape: ShapeKind::Cylinder,
                radius_m: 2000.0,
                height_m: 500.0,
            },
            terrain: Terrain::basic(TerrainSource::Synthetic, None, Some(paper_range())),
            planner: Planner::paper(1),
            sites: paper_sites(),
        }
    }
}

fn site(name: &str, x_m: f64, y_m: f64) -> Site {
    Site {
        name: name.to_string(),
        x_m,
        y_m,
        z_m: None,
        geo: None,
    }
}

/// The synthetic range of the built-in scenario: 40 km × 30 km at 50 m on a
/// 6 km plateau. Two steep north–south ridges (crests ~10 km, 2 km above the
/// cloud top) at x = 12.5 km and x = 27.5 km, each cut by a gap at
/// y ≈ 15 km; the sites lie on their east flanks at ~7.3 km, in the lee of
/// the afternoon sun; the depot flies from a col at 7.3 km between two
/// central peaks; a field of towers (narrow peaks rising to ~10 km) stands on
/// a triangular lattice between them and casts the afternoon shadows the
/// tours fly through. `docs/MODEL.md` gives the reasoning and the measurements.
fn paper_range() -> SyntheticTerrain {
    let mut peaks = vec![
        // The depot's col between two central peaks.
        peak(DEPOT_X_M - 2_000.0, DEPOT_Y_M, 2_200.0, 1_300.0),
        peak(DEPOT_X_M + 2_000.0, DEPOT_Y_M, 2_200.0, 1_300.0),
        // Summits on the ridges.
        peak(WEST_RIDGE_X_M, 21_000.0, 300.0, 900.0),
        peak(EAST_RIDGE_X_M, 9_000.0, 300.0, 900.0),
    ];
    peaks.extend(paper_towers());
    SyntheticTerrain {
        x_min_m: 0.0,
        y_min_m: 0.0,
        width_m: 40_000.0,
        depth_m: 30_000.0,
        cell_size_m: 50.0,
        base_height_m: 6_000.0,
        noise_amplitude_m: 120.0,
        noise_wavelength_m: 2_500.0,
        seed: 2021,
        peaks,
        ridges: vec![
            Ridge {
                x0_m: WEST_RIDGE_X_M,
                y0_m: 2_000.0,
                x1_m: WEST_RIDGE_X_M,
                y1_m: 12_800.0,
                height_m: RIDGE_HEIGHT_M,
                half_width_m: 400.0,
            },
            Ridge {
                x0_m: WEST_RIDGE_X_M,
                y0_m: 17_200.0,
                x1_m: WEST_RIDGE_X_M,
                y1_m: 28_000.0,
                height_m: RIDGE_HEIGHT_M,
                half_width_m: 400.0,
            },
            Ridge {
                x0_m: EAST_RIDGE_X_M,
                y0_m: 2_000.0,
                x1_m: EAST_RIDGE_X_M,
                y1_m: 12_800.0,
                height_m: RIDGE_HEIGHT_M - 100.0,
                half_width_m: 400.0,
            },
            Ridge {
                x0_m: EAST_RIDGE_X_M,
                y0_m: 17_200.0,
                x1_m: EAST_RIDGE_X_M,
                y1_m: 28_000.0,
                height_m: RIDGE_HEIGHT_M - 100.0,
                half_width_m: 400.0,
            },
        ],
    }
}

/// The depot's position [m east, m north], on the col between the central peaks.
const DEPOT_X_M: f64 = 20_000.0;
const DEPOT_Y_M: f64 = 15_000.0;
/// Crest lines of the western and eastern ridges [m east].
const WEST_RIDGE_X_M: f64 = 12_500.0;
const EAST_RIDGE_X_M: f64 = 27_500.0;
/// Height of the western ridge above the plateau [m] (the eastern one is 100 m lower).
const RIDGE_HEIGHT_M: f64 = 4_000.0;
/// Sites' distance east of their ridge's crest line [m]: ground at ~7.3 km.
const SITE_EAST_OF_CREST_M: f64 = 600.0;
/// Tower lattice spacing [m] (triangular: rows `spacing·√3/2` apart, odd rows offset by half).
const TOWER_SPACING_M: f64 = 3_000.0;
/// Tower height above the plateau [m].
const TOWER_HEIGHT_M: f64 = 4_000.0;
/// Tower Gaussian σ [m].
const TOWER_RADIUS_M: f64 = 250.0;
/// No tower within this distance of a site [m], of the depot [m], or of a ridge's crest line [m].
const TOWER_CLEAR_OF_SITE_M: f64 = 2_500.0;
const TOWER_CLEAR_OF_DEPOT_M: f64 = 3_500.0;
const TOWER_CLEAR_OF_RIDGE_M: f64 = 1_500.0;

/// The towers of the built-in range: the nodes of a triangular lattice over
/// the range (1.5 km from its edges) that keep clear of the ridges, the
/// sites and the depot.
fn paper_towers() -> Vec<Peak> {
    let sites = paper_sites();
    let row_step_m = (TOWER_SPACING_M * 3f64.sqrt() / 2.0).round();
    let mut towers = Vec::new();
    let mut row = 0u32;
    loop {
        let y = 1_500.0 + row as f64 * row_step_m;
        if y >= 29_000.0 {
            break;
        }
        let mut x = 1_500.0
            + if row % 2 == 1 {
                TOWER_SPACING_M / 2.0
            } else {
                0.0
            };
        while x < 39_000.0 {
            let clear_of_ridges = (x - WEST_RIDGE_X_M).abs() > TOWER_CLEAR_OF_RIDGE_M
                && (x - EAST_RIDGE_X_M).abs() > TOWER_CLEAR_OF_RIDGE_M;
            let clear_of_depot = (x - DEPOT_X_M).hypot(y - DEPOT_Y_M) > TOWER_CLEAR_OF_DEPOT_M;
            let clear_of_sites = sites
                .iter()
                .all(|s| (x - s.x_m).hypot(y - s.y_m) > TOWER_CLEAR_OF_SITE_M);
            if clear_of_ridges && clear_of_depot && clear_of_sites {
                towers.push(peak(x, y, TOWER_HEIGHT_M, TOWER_RADIUS_M));
            }
            x += TOWER_SPACING_M;
        }
        row += 1;
    }
    towers
}

/// The built-in sites, on the ridges' east flanks (15 m nearer the crest on the
/// eastern ridge, which is 100 m lower).
fn paper_sites() -> Vec<Site> {
    vec![
        site(
            "north-west flank",
            WEST_RIDGE_X_M + SITE_EAST_OF_CREST_M,
            22_500.0,
        ),
        site(
            "south-west flank",
            WEST_RIDGE_X_M + SITE_EAST_OF_CREST_M,
            7_500.0,
        ),
        site(
            "south-east flank",
            EAST_RIDGE_X_M + SITE_EAST_OF_CREST_M - 15.0,
            7_500.0,
        ),
        site(
            "north-east flank",
            EAST_RIDGE_X_M + SITE_EAST_OF_CREST_M - 15.0,
            22_500.0,
        ),
    ]
}

fn peak(x_m: f64, y_m: f64, height_m: f64, radius_m: f64) -> Peak {
    Peak {
        x_m,
        y_m,
        height_m,
        radius_m,
    }
}
