//! The checks of [`Scenario::validate`], one function per section of the
//! file. Each refusal names the file, the field and the value and says what
//! is allowed; `docs/RELIABILITY.md` lists them. Checks that need the terrain
//! (sites inside it and above it, depot clearance, neighbourhoods that can be
//! entered) are made when the world is built, by `solar-uav-setup`.

use crate::error::{ScenarioError, Shown};
use solar_uav_world::dem::Crs;

use crate::limits::{
    check_sun_range, MAX_GRID_NODES, MAX_SAFETY_DISTANCE_M, MAX_SAMPLES_PER_TREE, MAX_SITES,
    MAX_SPEED_M_S, MIN_SPEED_M_S,
};
use crate::scenario::{
    Aircraft, Altitude, CloudSource, Clouds, Energy, GeoPosition, InitialHeading, Mission,
    NeighbourhoodSpec, Planner, Scenario, ShapeKind, Site, Terrain, TerrainSource, Wind, WindModel,
};

impl Scenario {
    /// Checks every value against its allowed range, section by section.
    /// Terrain-dependent checks (sites inside the terrain and above it, depot
    /// clearance) are made when the world is built.
    pub fn validate(&self, file: &str) -> Result<(), ScenarioError> {
        self.validate_sections(file)?;
        check_at_least_one_site(&self.sites, file)
    }

    /// [`Scenario::validate`] for the rest of a mission re-planned from the
    /// air, which may have no site left: the flight back to the depot.
    pub fn validate_rest_of_mission(&self, file: &str) -> Result<(), ScenarioError> {
        self.validate_sections(file)
    }

    fn validate_sections(&self, file: &str) -> Result<(), ScenarioError> {
        let v = Checker { file };
        check_place_and_time(self, &v)?;
        check_aircraft(&self.aircraft, &v)?;
        check_energy(&self.energy, &v)?;
        check_clouds(&self.clouds, &v)?;
        check_wind(&self.wind, &v)?;
        check_mission(&self.mission, &self.aircraft, &v)?;
        check_neighbourhood(&self.neighbourhood, &v)?;
        check_terrain(&self.terrain, &v)?;
        check_planner(&self.planner, &self.mission, &v)?;
        check_sites(&self.sites, &v)
    }
}

/// `[place]` and `[time]`: the local frame's origin, the offset, the start and the sun model's range.
fn check_place_and_time(s: &Scenario, v: &Checker) -> Result<(), ScenarioError> {
    let file = v.file;
    v.range(
        "place.latitude_deg",
        s.place.latitude_deg,
        -90.0,
        90.0,
        "a latitude in degrees from -90 to 90",
    )?;
    v.range(
        "place.longitude_deg",
        s.place.longitude_deg,
        -180.0,
        180.0,
        "a longitude in degrees from -180 to 180",
    )?;
    // The local frame's origin (its axes degenerate at the poles).
    s.local_frame(file)?;
    v.finite("place.utc_offset_h", s.place.utc_offset_h)?;
    s.start_time().map_err(|e| e.in_file(file))?;
    check_sun_range(s, file)?;
    Ok(())
}

/// `[aircraft]`: the airframe of (8), the panels and the control bounds.
fn check_aircraft(a: &Aircraft, v: &Checker) -> Result<(), ScenarioError> {
    v.unit_interval("aircraft.motor_efficiency", a.motor_efficiency)?;
    v.unit_interval("aircraft.panel_efficiency", a.panel_efficiency)?;
    v.positive("aircraft.wing_area_m2", a.wing_area_m2, "square metres")?;
    v.non_negative("aircraft.panel_area_m2", a.panel_area_m2, "square metres")?;
    v.positive("aircraft.weight_n", a.weight_n, "newtons")?;
    v.non_negative("aircraft.static_power_w", a.static_power_w, "watts")?;
    v.range(
        "aircraft.speed_m_s",
        a.speed_m_s,
        MIN_SPEED_M_S,
        MAX_SPEED_M_S,
        &format!(
            "an airspeed from {} to {} m/s",
            MIN_SPEED_M_S, MAX_SPEED_M_S
        ),
    )?;
    v.non_negative(
        "aircraft.parasitic_drag_coefficient",
        a.parasitic_drag_coefficient,
        "a dimensionless coefficient",
    )?;
    v.positive(
        "aircraft.aspect_ratio",
        a.aspect_ratio,
        "a dimensionless ratio",
    )?;
    v.unit_interval("aircraft.oswald_efficiency", a.oswald_efficiency)?;
    v.positive(
        "aircraft.air_density_kg_m3",
        a.air_density_kg_m3,
        "kilograms per cubic metre",
    )?;
    v.positive(
        "aircraft.pitch_rate_max_deg_per_min",
        a.pitch_rate_max_deg_per_min,
        "degrees per minute",
    )?;
    v.open_range(
        "aircraft.bank_max_deg",
        a.bank_max_deg,
        (0.0, 90.0),
        "a bank angle in degrees, above 0 and below 90",
    )?;
    v.count("aircraft.n_mu", a.n_mu as u64, 1, 50)?;
    v.count("aircraft.n_phi", a.n_phi as u64, 1, 50)?;
    v.open_range(
        "aircraft.theta_max_deg",
        a.theta_max_deg,
        (0.0, 90.0),
        "a flight path angle bound in degrees, above 0 and below 90",
    )?;
    Ok(())
}

/// `[energy]`: battery capacity, initial energy, reserve and irradiance.
fn check_energy(e: &Energy, v: &Checker) -> Result<(), ScenarioError> {
    v.positive("energy.e_max_wh", e.e_max_wh, "watt-hours")?;
    v.positive("energy.e0_wh", e.e0_wh, "watt-hours")?;
    v.refuse_if(
        e.e0_wh > e.e_max_wh,
        "energy.e0_wh",
        e.e0_wh,
        "at most energy.e_max_wh",
        e.e_max_wh,
    )?;
    v.non_negative("energy.reserve_wh", e.reserve_wh, "watt-hours")?;
    v.refuse_if(
        e.reserve_wh >= e.e0_wh,
        "energy.reserve_wh",
        e.reserve_wh,
        "below energy.e0_wh",
        e.e0_wh,
    )?;
    v.non_negative(
        "energy.irradiance_w_m2",
        e.irradiance_w_m2,
        "watts per square metre",
    )?;
    Ok(())
}

/// `[clouds]`: the layer of (4).
fn check_clouds(c: &Clouds, v: &Checker) -> Result<(), ScenarioError> {
    v.altitude("clouds.z_low_m", c.z_low_m)?;
    v.altitude("clouds.z_up_m", c.z_up_m)?;
    v.refuse_if(
        c.z_up_m < c.z_low_m,
        "clouds.z_up_m",
        c.z_up_m,
        "at least clouds.z_low_m",
        c.z_low_m,
    )?;
    v.non_negative(
        "clouds.beta_c_per_m",
        c.beta_c_per_m,
        "an absorption coefficient per metre",
    )?;
    match c.source {
        CloudSource::Layer => v.refuse_if(
            !c.paths.is_empty(),
            "clouds.paths",
            "given with clouds.source = \"layer\"",
            "only with clouds.source",
            "\"grib2\"",
        )?,
        CloudSource::Grib2 => {
            if c.paths.is_empty() {
                return Err(ScenarioError::value(
                    v.file,
                    "clouds.paths",
                    "[]",
                    "at least one GRIB2 file with the cloud base and top heights",
                ));
            }
            v.refuse_if(
                !c.enabled,
                "clouds.source",
                "\"grib2\" with clouds.enabled = false",
                "clouds.enabled",
                "true",
            )?;
        }
    }
    Ok(())
}

/// Fastest wind accepted [m/s]: well above any a small UAV meets and far from overflowing anything.
pub const MAX_WIND_SPEED_M_S: f64 = 100.0;

/// `[wind]`: the fields of the model chosen, and only those.
fn check_wind(w: &Wind, v: &Checker) -> Result<(), ScenarioError> {
    let speed = |field: &str, x: f64| {
        v.range(
            field,
            x,
            0.0,
            MAX_WIND_SPEED_M_S,
            &format!("a wind speed in m/s from 0 to {MAX_WIND_SPEED_M_S}"),
        )
    };
    let from = |field: &str, x: f64| {
        v.range(
            field,
            x,
            0.0,
            360.0,
            "the direction the wind blows from, in degrees clockwise from true north, 0 to 360",
        )
    };
    let model = match w.model {
        WindModel::None => "none",
        WindModel::Constant => "constant",
        WindModel::Layers => "layers",
        WindModel::Grib2 => "grib2",
    };
    let only_with = |field: &str, given: bool, wanted: &str| {
        v.refuse_if(
            given,
            field,
            format!("given with wind.model = \"{model}\""),
            "only with wind.model",
            format!("\"{wanted}\""),
        )
    };
    only_with(
        "wind.speed_m_s",
        w.speed_m_s.is_some() && w.model != WindModel::Constant,
        "constant",
    )?;
    only_with(
        "wind.from_deg",
        w.from_deg.is_some() && w.model != WindModel::Constant,
        "constant",
    )?;
    only_with(
        "wind.layers",
        !w.layers.is_empty() && w.model != WindModel::Layers,
        "layers",
    )?;
    only_with(
        "wind.paths",
        !w.paths.is_empty() && w.model != WindModel::Grib2,
        "grib2",
    )?;
    match w.model {
        WindModel::None => {}
        WindModel::Constant => {
            let (Some(s), Some(f)) = (w.speed_m_s, w.from_deg) else {
                return Err(ScenarioError::value(
                    v.file,
                    "wind.model",
                    "\"constant\"",
                    "with both wind.speed_m_s and wind.from_deg",
                ));
            };
            speed("wind.speed_m_s", s)?;
            from("wind.from_deg", f)?;
        }
        WindModel::Layers => {
            if w.layers.is_empty() {
                return Err(ScenarioError::value(
                    v.file,
                    "wind.layers",
                    "[]",
                    "at least one layer { altitude_m, speed_m_s, from_deg }",
                ));
            }
            for (i, l) in w.layers.iter().enumerate() {
                v.altitude(&format!("wind.layers[{i}].altitude_m"), l.altitude_m)?;
                speed(&format!("wind.layers[{i}].speed_m_s"), l.speed_m_s)?;
                from(&format!("wind.layers[{i}].from_deg"), l.from_deg)?;
                if let Some(j) = w.layers[..i]
                    .iter()
                    .position(|o| o.altitude_m == l.altitude_m)
                {
                    return Err(ScenarioError::value(
                        v.file,
                        &format!("wind.layers[{i}].altitude_m"),
                        Shown(l.altitude_m),
                        format!("an altitude no other layer has (wind.layers[{j}] has it)"),
                    ));
                }
            }
        }
        WindModel::Grib2 => {
            if w.paths.is_empty() {
                return Err(ScenarioError::value(
                    v.file,
                    "wind.paths",
                    "[]",
                    "at least one GRIB2 file holding the u and v wind components",
                ));
            }
        }
    }
    Ok(())
}

/// `[mission]`: safety distance, initial attitude, depot and ceiling (the initial pitch within the aircraft's bound).
fn check_mission(m: &Mission, a: &Aircraft, v: &Checker) -> Result<(), ScenarioError> {
    let file = v.file;
    v.positive("mission.safety_distance_m", m.safety_distance_m, "metres")?;
    if m.safety_distance_m > MAX_SAFETY_DISTANCE_M {
        return Err(ScenarioError::value(
            file,
            "mission.safety_distance_m",
            Shown(m.safety_distance_m),
            format!(
                "a safety distance above 0 and at most {} m",
                MAX_SAFETY_DISTANCE_M
            ),
        ));
    }
    if let InitialHeading::Degrees(d) = m.initial_psi_deg {
        v.range(
            "mission.initial_psi_deg",
            d,
            -360.0,
            360.0,
            "a heading in degrees from -360 to 360",
        )?;
    }
    v.range(
        "mission.initial_theta_deg",
        m.initial_theta_deg,
        -a.theta_max_deg,
        a.theta_max_deg,
        &format!(
            "a flight path angle in degrees within ±aircraft.theta_max_deg = ±{}",
            a.theta_max_deg
        ),
    )?;
    if let Some(g) = &m.depot.geo {
        check_geo(file, "mission.depot", g, true)?;
    } else {
        v.coordinate("mission.depot.x_m", m.depot.x_m)?;
        v.coordinate("mission.depot.y_m", m.depot.y_m)?;
        v.altitude("mission.depot.z_m", m.depot.z_m)?;
    }
    v.altitude("mission.ceiling_m", m.ceiling_m)?;
    v.refuse_if(
        m.depot.z_m > m.ceiling_m,
        "mission.depot.z_m",
        m.depot.z_m,
        "at most mission.ceiling_m",
        m.ceiling_m,
    )?;
    Ok(())
}

/// `[neighbourhood]`: the shape every site and the depot share.
fn check_neighbourhood(n: &NeighbourhoodSpec, v: &Checker) -> Result<(), ScenarioError> {
    v.length("neighbourhood.radius_m", n.radius_m)?;
    if n.shape == ShapeKind::Cylinder {
        v.length("neighbourhood.height_m", n.height_m)?;
    } else {
        v.finite("neighbourhood.height_m", n.height_m)?;
    }
    Ok(())
}

/// `[terrain]`: the fields of the chosen source.
fn check_terrain(t: &Terrain, v: &Checker) -> Result<(), ScenarioError> {
    let file = v.file;
    match t.source {
        TerrainSource::Synthetic => {
            check_dem_terrain(file, t)?;
            let s = t.synthetic.as_ref().ok_or_else(|| {
                ScenarioError::value(
                    file,
                    "terrain.synthetic",
                    "missing",
                    "a [terrain.synthetic] table when terrain.source = \"synthetic\"",
                )
            })?;
            v.coordinate("terrain.synthetic.x_min_m", s.x_min_m)?;
            v.coordinate("terrain.synthetic.y_min_m", s.y_min_m)?;
            v.positive("terrain.synthetic.width_m", s.width_m, "metres")?;
            v.positive("terrain.synthetic.depth_m", s.depth_m, "metres")?;
            v.coordinate("terrain.synthetic.width_m", s.x_min_m + s.width_m)?;
            v.coordinate("terrain.synthetic.depth_m", s.y_min_m + s.depth_m)?;
            v.positive("terrain.synthetic.cell_size_m", s.cell_size_m, "metres")?;
            let cells = (s.width_m / s.cell_size_m + 1.0) * (s.depth_m / s.cell_size_m + 1.0);
            let grid_ok = cells <= MAX_GRID_NODES as f64
                && s.width_m >= s.cell_size_m
                && s.depth_m >= s.cell_size_m;
            if !grid_ok {
                return Err(ScenarioError::value(
                    file,
                    "terrain.synthetic.cell_size_m",
                    Shown(s.cell_size_m),
                    format!("a spacing giving at least 2 nodes per axis and at most {MAX_GRID_NODES} nodes in all (this gives {})", Shown(cells.round())),
                ));
            }
            v.altitude("terrain.synthetic.base_height_m", s.base_height_m)?;
            v.non_negative(
                "terrain.synthetic.noise_amplitude_m",
                s.noise_amplitude_m,
                "metres",
            )?;
            v.altitude("terrain.synthetic.noise_amplitude_m", s.noise_amplitude_m)?;
            v.positive(
                "terrain.synthetic.noise_wavelength_m",
                s.noise_wavelength_m,
                "metres",
            )?;
            for (i, p) in s.peaks.iter().enumerate() {
                let f = |k: &str| format!("terrain.synthetic.peaks[{i}].{k}");
                v.coordinate(&f("x_m"), p.x_m)?;
                v.coordinate(&f("y_m"), p.y_m)?;
                v.altitude(&f("height_m"), p.height_m)?;
                v.length(&f("radius_m"), p.radius_m)?;
            }
            for (i, r) in s.ridges.iter().enumerate() {
                let f = |k: &str| format!("terrain.synthetic.ridges[{i}].{k}");
                v.coordinate(&f("x0_m"), r.x0_m)?;
                v.coordinate(&f("y0_m"), r.y0_m)?;
                v.coordinate(&f("x1_m"), r.x1_m)?;
                v.coordinate(&f("y1_m"), r.y1_m)?;
                v.altitude(&f("height_m"), r.height_m)?;
                v.length(&f("half_width_m"), r.half_width_m)?;
            }
        }
        TerrainSource::EsriAscii | TerrainSource::Geotiff | TerrainSource::SrtmHgt => {
            check_dem_terrain(file, t)?;
        }
    }
    Ok(())
}

/// `[planner]`: the tunables of Algorithms 1–3 (the sampling band below the ceiling).
fn check_planner(p: &Planner, m: &Mission, v: &Checker) -> Result<(), ScenarioError> {
    let file = v.file;
    v.positive("planner.delta_s", p.delta_s, "seconds")?;
    if p.delta_s > 3600.0 {
        return Err(ScenarioError::value(
            file,
            "planner.delta_s",
            p.delta_s,
            "an edge duration in seconds, above 0 and at most 3600",
        ));
    }
    v.count("planner.k", p.k, 1, MAX_SAMPLES_PER_TREE)?;
    if !(0.0..1.0).contains(&p.goal_bias) {
        return Err(ScenarioError::value(
            file,
            "planner.goal_bias",
            p.goal_bias,
            "a probability from 0 (inclusive) to 1 (exclusive)",
        ));
    }
    if let Some(z) = p.sample_z_min_m {
        v.altitude("planner.sample_z_min_m", z)?;
        v.refuse_if(
            z >= m.ceiling_m,
            "planner.sample_z_min_m",
            Shown(z),
            "below mission.ceiling_m",
            Shown(m.ceiling_m),
        )?;
    }
    if let Some(m) = p.leg_sample_margin_m {
        v.positive("planner.leg_sample_margin_m", m, "metres")?;
    }
    if let Some(z) = p.sample_z_max_m {
        v.altitude("planner.sample_z_max_m", z)?;
        if let Some(lo) = p.sample_z_min_m {
            if z <= lo {
                return Err(ScenarioError::value(
                    file,
                    "planner.sample_z_max_m",
                    z,
                    format!("above planner.sample_z_min_m = {lo}"),
                ));
            }
        }
    }
    if !(p.horizon_h.is_finite() && p.horizon_h > 0.0 && p.horizon_h <= 48.0) {
        return Err(ScenarioError::value(
            file,
            "planner.horizon_h",
            p.horizon_h,
            "a planning horizon in hours, above 0 and at most 48",
        ));
    }
    v.non_negative("planner.energy_margin_wh", p.energy_margin_wh, "watt-hours")?;
    v.non_negative(
        "planner.suitable_tolerance_m",
        p.suitable_tolerance_m,
        "metres",
    )?;
    v.positive(
        "planner.connect_position_tolerance_m",
        p.connect_position_tolerance_m,
        "metres",
    )?;
    v.open_range(
        "planner.connect_heading_tolerance_deg",
        p.connect_heading_tolerance_deg,
        (0.0, 180.0),
        "a heading tolerance in degrees, above 0 and below 180",
    )?;
    v.positive("planner.near_gamma_m", p.near_gamma_m, "metres")?;
    v.positive("planner.near_radius_max_m", p.near_radius_max_m, "metres")?;
    v.count(
        "planner.rewire_subtree_limit",
        p.rewire_subtree_limit,
        1,
        1_000_000,
    )?;
    Ok(())
}

/// `[[sites]]`: at least one (a mission from the depot).
fn check_at_least_one_site(sites: &[Site], file: &str) -> Result<(), ScenarioError> {
    if sites.is_empty() {
        return Err(ScenarioError::value(
            file,
            "sites",
            "[]",
            "at least one [[sites]] entry",
        ));
    }
    Ok(())
}

/// `[[sites]]`: names unique and non-empty, positions in range.
fn check_sites(sites: &[Site], v: &Checker) -> Result<(), ScenarioError> {
    let file = v.file;
    if sites.len() > MAX_SITES {
        return Err(ScenarioError::value(
            file,
            "sites",
            sites.len(),
            format!("at most {MAX_SITES} sites"),
        ));
    }
    for (i, s) in sites.iter().enumerate() {
        if s.name.trim().is_empty() {
            return Err(ScenarioError::value(
                file,
                &format!("sites[{i}].name"),
                format!("{:?}", s.name),
                "a non-empty name",
            ));
        }
        if let Some(j) = sites[..i].iter().position(|o| o.name == s.name) {
            return Err(ScenarioError::value(
                file,
                &format!("sites[{i}].name"),
                format!("{:?}", s.name),
                format!("a name not used by another site (sites[{j}] has it)"),
            ));
        }
        if let Some(g) = &s.geo {
            check_geo(file, &format!("sites[{i}]"), g, false)?;
        } else {
            v.coordinate(&format!("sites[{i}].x_m"), s.x_m)?;
            v.coordinate(&format!("sites[{i}].y_m"), s.y_m)?;
        }
        if let Some(z) = s.z_m {
            v.altitude(&format!("sites[{i}].z_m"), z)?;
        }
    }
    Ok(())
}

/// Checks a geographic position's ranges; `field` is e.g. `mission.depot`.
fn check_geo(
    file: &str,
    field: &str,
    g: &GeoPosition,
    _needs_altitude: bool,
) -> Result<(), ScenarioError> {
    if !(g.lat_deg.is_finite() && g.lat_deg.abs() <= 89.9) {
        return Err(ScenarioError::value(
            file,
            &format!("{field}.lat_deg"),
            g.lat_deg,
            "a latitude in degrees from -89.9 to 89.9",
        ));
    }
    if !(g.lon_deg.is_finite() && g.lon_deg.abs() <= 180.0) {
        return Err(ScenarioError::value(
            file,
            &format!("{field}.lon_deg"),
            g.lon_deg,
            "a longitude in degrees from -180 to 180",
        ));
    }
    match g.altitude {
        Some(Altitude::AmslM(a)) if !a.is_finite() => Err(ScenarioError::value(
            file,
            &format!("{field}.alt_amsl_m"),
            a,
            "a finite altitude in metres above sea level",
        )),
        Some(Altitude::AglM(h)) if !(h.is_finite() && h >= 0.0) => Err(ScenarioError::value(
            file,
            &format!("{field}.alt_agl_m"),
            h,
            "a finite height in metres above the ground, at least 0",
        )),
        _ => Ok(()),
    }
}

/// Checks the DEM-related `[terrain]` fields for the source chosen.
fn check_dem_terrain(file: &str, t: &Terrain) -> Result<(), ScenarioError> {
    let resampled = match t.source {
        TerrainSource::Synthetic => false,
        TerrainSource::EsriAscii => t.crs.is_some(),
        TerrainSource::Geotiff | TerrainSource::SrtmHgt => true,
    };
    let source = match t.source {
        TerrainSource::Synthetic => "synthetic",
        TerrainSource::EsriAscii => "esri-ascii",
        TerrainSource::Geotiff => "geotiff",
        TerrainSource::SrtmHgt => "srtm-hgt",
    };
    let path_missing = t.path.as_deref().is_none_or(str::is_empty);
    match t.source {
        TerrainSource::Synthetic => {}
        TerrainSource::EsriAscii | TerrainSource::Geotiff => {
            if path_missing {
                return Err(ScenarioError::value(
                    file,
                    "terrain.path",
                    "missing",
                    format!("a file path when terrain.source = \"{source}\""),
                ));
            }
        }
        TerrainSource::SrtmHgt => {
            let list_ok = t
                .paths
                .as_ref()
                .is_some_and(|p| !p.is_empty() && p.iter().all(|s| !s.is_empty()));
            if path_missing != list_ok {
                // Neither or both.
                return Err(ScenarioError::value(
                    file,
                    "terrain.paths",
                    if list_ok { "given with terrain.path" } else { "missing" },
                    "either terrain.path = \"N47E011.hgt\" or terrain.paths = [\"N47E011.hgt\", ...] (tiles side by side) when terrain.source = \"srtm-hgt\"",
                ));
            }
        }
    }
    if t.paths.is_some() && t.source != TerrainSource::SrtmHgt {
        return Err(ScenarioError::value(
            file,
            "terrain.paths",
            "given",
            "terrain.paths only with terrain.source = \"srtm-hgt\"; use terrain.path",
        ));
    }
    if let Some(c) = &t.crs {
        if t.source != TerrainSource::EsriAscii {
            return Err(ScenarioError::value(
                file,
                "terrain.crs",
                format!("{c:?}"),
                format!("terrain.crs only with terrain.source = \"esri-ascii\" (a {source} file states its own CRS)"),
            ));
        }
        if Crs::parse(c).is_none() {
            return Err(ScenarioError::value(
                file,
                "terrain.crs",
                format!("{c:?}"),
                "\"EPSG:4326\" or a WGS 84 / UTM zone \"EPSG:32601\"..\"EPSG:32660\", \"EPSG:32701\"..\"EPSG:32760\"",
            ));
        }
    }
    let grid_fields = [
        ("terrain.voids", t.voids.map(|_| 0.0)),
        ("terrain.cell_size_m", t.cell_size_m),
        ("terrain.x_min_m", t.x_min_m),
        ("terrain.x_max_m", t.x_max_m),
        ("terrain.y_min_m", t.y_min_m),
        ("terrain.y_max_m", t.y_max_m),
        ("terrain.region", t.region.map(|_| 0.0)),
        ("terrain.region_margin_m", t.region_margin_m),
    ];
    for (name, v) in grid_fields {
        if v.is_some() && !resampled {
            return Err(ScenarioError::value(
                file,
                name,
                "given",
                format!("{name} only for a DEM resampled onto the local frame (geotiff, srtm-hgt, or esri-ascii with terrain.crs)"),
            ));
        }
        if let Some(x) = v {
            if !x.is_finite() {
                return Err(ScenarioError::value(file, name, x, "a finite number"));
            }
        }
    }
    if let Some(c) = t.cell_size_m {
        if c <= 0.0 {
            return Err(ScenarioError::value(
                file,
                "terrain.cell_size_m",
                c,
                "a positive spacing in metres",
            ));
        }
    }
    if let Some(m) = t.region_margin_m {
        if !(0.0..=crate::limits::MAX_COORDINATE_M).contains(&m) {
            return Err(ScenarioError::value(
                file,
                "terrain.region_margin_m",
                m,
                format!(
                    "a margin from 0 to {} m around the depot's and the sites' bounding box",
                    crate::limits::MAX_COORDINATE_M
                ),
            ));
        }
        if t.region == Some(crate::TerrainRegion::Dem) {
            return Err(ScenarioError::value(
                file,
                "terrain.region_margin_m",
                m,
                "terrain.region_margin_m only with terrain.region = \"mission\" (\"dem\" flies over the whole DEM)",
            ));
        }
    }
    for (lo, hi, a, b) in [
        ("terrain.x_min_m", "terrain.x_max_m", t.x_min_m, t.x_max_m),
        ("terrain.y_min_m", "terrain.y_max_m", t.y_min_m, t.y_max_m),
    ] {
        if let (Some(a), Some(b)) = (a, b) {
            if b <= a {
                return Err(ScenarioError::value(
                    file,
                    hi,
                    b,
                    format!("above {lo} = {a}"),
                ));
            }
        }
    }
    Ok(())
}

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    /// Refuses `field = value` if `bad`, saying what it must be: `relation`
    /// to the other field, e.g. `at most energy.e_max_wh`, whose value is
    /// `other`. (`bad` is the violation itself, so that a NaN not yet
    /// resolved — a geographic depot's altitude — is not refused.)
    fn refuse_if(
        &self,
        bad: bool,
        field: &str,
        value: impl std::fmt::Display,
        relation: &str,
        other: impl std::fmt::Display,
    ) -> Result<(), ScenarioError> {
        if bad {
            Err(ScenarioError::value(
                self.file,
                field,
                value,
                format!("{relation} = {other}"),
            ))
        } else {
            Ok(())
        }
    }
    fn finite(&self, field: &str, x: f64) -> Result<(), ScenarioError> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(ScenarioError::value(
                self.file,
                field,
                Shown(x),
                "a finite number",
            ))
        }
    }
    fn positive(&self, field: &str, x: f64, unit: &str) -> Result<(), ScenarioError> {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(ScenarioError::value(
                self.file,
                field,
                Shown(x),
                format!("a positive finite number ({unit})"),
            ))
        }
    }
    fn non_negative(&self, field: &str, x: f64, unit: &str) -> Result<(), ScenarioError> {
        if x.is_finite() && x >= 0.0 {
            Ok(())
        } else {
            Err(ScenarioError::value(
                self.file,
                field,
                Shown(x),
                format!("a finite number ≥ 0 ({unit})"),
            ))
        }
    }
    fn unit_interval(&self, field: &str, x: f64) -> Result<(), ScenarioError> {
        if x.is_finite() && x > 0.0 && x <= 1.0 {
            Ok(())
        } else {
            Err(ScenarioError::value(
                self.file,
                field,
                Shown(x),
                "an efficiency above 0 and at most 1",
            ))
        }
    }
    /// `field = x` if `inside`, else refused with `what` is allowed.
    fn accept(&self, field: &str, x: f64, inside: bool, what: &str) -> Result<(), ScenarioError> {
        if inside {
            Ok(())
        } else {
            Err(ScenarioError::value(self.file, field, Shown(x), what))
        }
    }
    /// A finite `x` in the closed interval [lo, hi].
    fn range(
        &self,
        field: &str,
        x: f64,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<(), ScenarioError> {
        self.accept(field, x, x.is_finite() && x >= lo && x <= hi, what)
    }
    /// A finite `x` in the open interval (lo, hi).
    fn open_range(
        &self,
        field: &str,
        x: f64,
        (lo, hi): (f64, f64),
        what: &str,
    ) -> Result<(), ScenarioError> {
        self.accept(field, x, x.is_finite() && x > lo && x < hi, what)
    }
    /// A finite `x` within ±`lim`, refused as "`noun` in metres from −lim to lim".
    fn within(&self, field: &str, x: f64, lim: f64, noun: &str) -> Result<(), ScenarioError> {
        let what = format!("{noun} in metres from {} to {}", Shown(-lim), Shown(lim));
        self.range(field, x, -lim, lim, &what)
    }
    /// A horizontal coordinate of the local frame: finite, within ±[`crate::limits::MAX_COORDINATE_M`].
    fn coordinate(&self, field: &str, x: f64) -> Result<(), ScenarioError> {
        self.within(field, x, crate::limits::MAX_COORDINATE_M, "a coordinate")
    }
    /// An altitude or height: finite, within ±[`crate::limits::MAX_ALTITUDE_M`].
    fn altitude(&self, field: &str, x: f64) -> Result<(), ScenarioError> {
        self.within(field, x, crate::limits::MAX_ALTITUDE_M, "an altitude")
    }
    /// A size: at least [`crate::limits::MIN_LENGTH_M`], at most [`crate::limits::MAX_COORDINATE_M`].
    fn length(&self, field: &str, x: f64) -> Result<(), ScenarioError> {
        let (lo, hi) = (crate::limits::MIN_LENGTH_M, crate::limits::MAX_COORDINATE_M);
        self.range(
            field,
            x,
            lo,
            hi,
            &format!("a length in metres from {lo} to {}", Shown(hi)),
        )
    }
    fn count(&self, field: &str, n: u64, lo: u64, hi: u64) -> Result<(), ScenarioError> {
        if (lo..=hi).contains(&n) {
            Ok(())
        } else {
            Err(ScenarioError::value(
                self.file,
                field,
                n,
                format!("an integer from {lo} to {hi}"),
            ))
        }
    }
}
