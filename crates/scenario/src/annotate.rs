//! Comments for the printed scenario: each field's symbol, unit and range, so
//! that `solar-uav scenario` prints a file ready to copy and edit.

/// Comment for a `section.key` (sections of arrays of tables without the index).
fn comment_for(section: &str, key: &str) -> Option<&'static str> {
    Some(match (section, key) {
        ("place", "latitude_deg") => "deg, north positive (Sydney; the paper's text has 33.87° S)",
        ("place", "longitude_deg") => "deg, east positive (151.21 E: the paper's 115.21 is a typo)",
        ("place", "utc_offset_h") => "h, local time minus UTC (AEDT)",
        ("time", "start_local") => "local civil time, offset from place.utc_offset_h",
        ("aircraft", "motor_efficiency") => "η_m, (0, 1]",
        ("aircraft", "panel_efficiency") => "η_s, (0, 1]",
        ("aircraft", "wing_area_m2") => "A_w, m²",
        ("aircraft", "panel_area_m2") => "A_s, m²",
        ("aircraft", "weight_n") => "W, N",
        ("aircraft", "static_power_w") => "P_0, W",
        ("aircraft", "speed_m_s") => "V, m/s",
        ("aircraft", "parasitic_drag_coefficient") => "C_D0",
        ("aircraft", "aspect_ratio") => "R_a",
        ("aircraft", "oswald_efficiency") => "ε, (0, 1]",
        ("aircraft", "air_density_kg_m3") => "ρ, kg/m³ (constant, as in the paper)",
        ("aircraft", "pitch_rate_max_deg_per_min") => "U_max, deg/min: |μ| ≤ U_max",
        ("aircraft", "bank_max_deg") => "Φ_max, deg: |φ| ≤ Φ_max",
        ("aircraft", "n_mu") => "2 n_μ + 1 pitch rates in the control set",
        ("aircraft", "n_phi") => "2 n_φ + 1 bank angles in the control set",
        ("aircraft", "theta_max_deg") => {
            "optional bound on |θ|, deg (default 10; the paper has none)"
        }
        ("aircraft", "negative_thrust") => {
            "\"floor-at-zero\" (P_m ≥ 0) or \"as-written\" (eq. 8 may go negative)"
        }
        ("energy", "e_max_wh") => "E_max, Wh",
        ("energy", "e0_wh") => "E_0, Wh",
        ("energy", "reserve_wh") => {
            "optional, Wh: require E(t) ≥ reserve (0: the paper's E(t) > 0)"
        }
        ("energy", "irradiance_w_m2") => "G, W/m² above the clouds",
        ("clouds", "enabled") => "false: no cloud attenuation",
        ("clouds", "z_low_m") => "Z_low, m above sea level",
        ("clouds", "z_up_m") => "Z_up, m above sea level",
        ("clouds", "beta_c_per_m") => "β_c, 1/m (as in the paper's reference [23])",
        ("clouds", "source") => {
            "optional: \"layer\" (default: z_low_m..z_up_m everywhere) or \"grib2\" (a forecast's base and top)"
        }
        ("clouds", "paths") => "GRIB2 files with the cloud base and top, relative to this file",
        ("wind", "model") => "\"none\" (still air), \"constant\", \"layers\" or \"grib2\"",
        ("wind", "speed_m_s") => "m/s, 0..100",
        ("wind", "from_deg") => "deg clockwise from true north, where the wind blows FROM",
        ("wind", "paths") => "GRIB2 files with UGRD/VGRD, relative to this file",
        ("wind.layers", "altitude_m") => "m above sea level; u and v are linear between layers",
        ("wind.layers", "speed_m_s") => "m/s, 0..100",
        ("wind.layers", "from_deg") => "deg clockwise from true north, where the wind blows FROM",
        ("terrain", "region") => {
            "optional: \"mission\" (default: the sites' box plus region_margin_m) or \"dem\" (the whole DEM)"
        }
        ("terrain", "region_margin_m") => "optional, m around the depot's and the sites' box (default 3000)",
        ("mission", "safety_distance_m") => "d_s, m: least Euclidean distance to the terrain",
        ("mission", "ceiling_m") => {
            "m above sea level: top of the flight space X (the paper states none; docs/MODEL.md, interpretations)"
        }
        ("mission", "initial_psi_deg") => {
            "ψ_0: \"toward-first-site\" or deg from east, counter-clockwise"
        }
        ("mission", "initial_theta_deg") => "θ_0, deg",
        ("mission", "visiting_order") => "\"tsp\" (Euclidean TSP), \"given\" (file order) or \"fastest\" (of the 5 shortest orders, the one fastest finishes first)",
        ("mission.depot", "x_m") => "m east",
        ("mission.depot", "y_m") => "m north",
        ("mission.depot", "z_m") => "m above sea level",
        ("neighbourhood", "shape") => {
            "\"cylinder\" (site at the centre of its bottom base) or \"sphere\""
        }
        ("neighbourhood", "radius_m") => "m",
        ("neighbourhood", "height_m") => "m, cylinder only",
        ("terrain", "source") => {
            "\"synthetic\", \"esri-ascii\" (path = \"FILE.asc\"), \"geotiff\" (path) or \"srtm-hgt\" (paths)"
        }
        ("terrain", "path") => "file; a relative path is taken from this scenario file's folder",
        ("terrain", "paths") => "SRTM tiles side by side; relative paths from this scenario file's folder",
        ("terrain", "crs") => "optional, esri-ascii only: \"EPSG:4326\" or \"EPSG:326zz\"/\"EPSG:327zz\" (UTM)",
        ("terrain", "voids") => "optional, for holes inside the DEM's data: \"fill\" (neighbour mean, default) or \"refuse\"; nodata reaching the DEM's edge is never flown over",
        ("terrain", "cell_size_m") => "optional, m: local grid spacing (default: the DEM's)",
        ("terrain", "x_min_m") | ("terrain", "x_max_m") | ("terrain", "y_min_m") | ("terrain", "y_max_m") => {
            "optional, m: local grid bounds (default: as far as the DEM reaches)"
        }
        ("mission.depot", "lat_deg") | ("sites", "lat_deg") => "deg, WGS 84 (instead of x_m, y_m)",
        ("mission.depot", "lon_deg") | ("sites", "lon_deg") => "deg, WGS 84",
        ("mission.depot", "alt_amsl_m") | ("sites", "alt_amsl_m") => "m above mean sea level",
        ("mission.depot", "alt_agl_m") | ("sites", "alt_agl_m") => "m above the terrain there",
        ("terrain.synthetic", "cell_size_m") => "m, grid spacing",
        ("terrain.synthetic", "base_height_m") => "m above sea level",
        ("terrain.synthetic", "noise_amplitude_m") => "m, fractal roughness",
        ("terrain.synthetic", "noise_wavelength_m") => "m, first octave",
        ("terrain.synthetic.peaks", "height_m") => "m above the base",
        ("terrain.synthetic.peaks", "radius_m") => "m, Gaussian σ",
        ("terrain.synthetic.ridges", "height_m") => "m above the base",
        ("terrain.synthetic.ridges", "half_width_m") => "m, Gaussian σ across the crest",
        ("planner", "delta_s") => "δ, s per tree edge",
        ("planner", "k") => "K, samples per tree",
        ("planner", "seed") => "seed of every random stream",
        ("planner", "goal_bias") => "probability of sampling inside the goal neighbourhood, [0, 1)",
        ("planner", "sample_z_min_m") => {
            "optional, m: lowest sample altitude (default: lowest neighbourhood top or the depot; the paper samples all of X)"
        }
        ("planner", "sample_z_max_m") => {
            "optional, m: highest sample altitude (default: 500 m above the cloud top)"
        }
        ("planner", "leg_sample_margin_m") => {
            "optional, m: each leg samples within this of its start and goal (default: everywhere)"
        }
        ("planner", "horizon_h") => "h, no vertex later than this",
        ("planner", "energy_margin_wh") => "Wh kept above the reserve for the independent check",
        ("planner", "suitable_tolerance_m") => {
            "m, SuitableInput: controls this close to the best compared by energy"
        }
        ("planner", "connect_position_tolerance_m") => "m, Reachable: position tolerance",
        ("planner", "connect_heading_tolerance_deg") => "deg, Reachable: heading tolerance",
        ("planner", "near_gamma_m") => "m, Near radius γ (ln n / n)^(1/3)",
        ("planner", "near_radius_max_m") => "m, Near radius cap",
        ("planner", "rewire_subtree_limit") => "largest subtree one rewire re-propagates",
        ("sites", "z_m") => "optional, m above sea level (default: the terrain height)",
        _ => return None,
    })
}

/// Comment block printed above the first `[[terrain.synthetic.peaks]]`.
const PEAKS_COMMENT: &str = "\
# Gaussian peaks added to the base. Most of the built-in scenario's are towers (σ = 250 m,
# 4000 m above the 6000 m plateau: summits near 10 km, above Everest; flanks up to 84°,
# the largest slope h/σ·e^(-1/2) = 9.7): an engineered shadow caster, not a stand-in for
# real mountains. Under the paper's clouds (β_c = 0.01 /m) a UAV that must harvest stays
# within a few hundred metres below the 8000 m cloud top, and the 13:00 sun stands 79° high:
# only terrain rising far above that band, with flanks steeper than the sun, shades it.
# docs/MODEL.md, \"The built-in scenario\".
";

/// Adds a header and `# comment`s to the plain TOML of a scenario.
pub(crate) fn annotate_scenario_toml(plain: &str) -> String {
    let mut out = String::from(
        "# solar-uav scenario. Units are in the names (SI unless _deg, _wh, _h); docs/MODEL.md explains\n\
         # every parameter. Every field is required unless its comment says optional.\n",
    );
    let mut section = String::new();
    for line in plain.lines() {
        let trimmed = line.trim();
        if let Some(name) = trimmed
            .strip_prefix("[[")
            .and_then(|s| s.strip_suffix("]]"))
        {
            if name == "terrain.synthetic.peaks" && section != name {
                out.push('\n');
                out.push_str(PEAKS_COMMENT);
            } else {
                out.push('\n');
            }
            section = name.to_string();
            out.push_str(line);
        } else if let Some(name) = trimmed.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
            section = name.to_string();
            out.push('\n');
            out.push_str(line);
        } else if let Some((key, _)) = trimmed.split_once(" = ") {
            out.push_str(line);
            if let Some(c) = comment_for(&section, key.trim()) {
                out.push_str("  # ");
                out.push_str(c);
            }
        } else if !trimmed.is_empty() {
            out.push_str(line);
        } else {
            continue;
        }
        out.push('\n');
    }
    out
}
