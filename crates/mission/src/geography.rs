//! Geography of a scenario: the local frame's origin, positions given as
//! latitude/longitude, and terrain from real DEM files.
//!
//! The planner works in a local east-north-up frame, the tangent plane at
//! the origin `place.latitude_deg`, `place.longitude_deg` (see
//! `solar_uav_world::geodesy` and docs/MODEL.md, "Real terrain and
//! geographic coordinates"). The depot and the sites may be given as
//! `lat_deg`, `lon_deg` with `alt_amsl_m` (above sea level) or `alt_agl_m`
//! (above the terrain there); [`resolve_positions`] turns them into the
//! frame's `x_m`, `y_m`, `z_m` once the terrain is loaded.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use solar_uav_world::dem::{self, Crs, LocalGridSpec, VoidPolicy};
use solar_uav_world::geodesy::LocalFrame;
use solar_uav_world::HeightField;

use crate::error::ScenarioError;
use crate::scenario::{
    Altitude, GeoPosition, Point, Scenario, Site, Terrain, TerrainSource, VoidHandling,
};

/// How far a given `x_m`/`y_m`/`z_m` may differ from the value its
/// geographic position gives [m] (both may be present, e.g. in summary.json).
pub const GEO_AGREEMENT_TOLERANCE_M: f64 = 0.01;

/// The TOML/JSON form of a [`Point`]: local coordinates or a geographic position.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRepr {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    x_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    y_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    z_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    lat_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    lon_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    alt_amsl_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    alt_agl_m: Option<f64>,
}

/// The TOML/JSON form of a [`Site`].
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiteRepr {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    x_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    y_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    z_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    lat_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    lon_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    alt_amsl_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    alt_agl_m: Option<f64>,
}

/// The geographic part of a representation, checked for consistency.
fn geo_of(
    lat: Option<f64>,
    lon: Option<f64>,
    amsl: Option<f64>,
    agl: Option<f64>,
    z_m: Option<f64>,
) -> Result<Option<GeoPosition>, String> {
    let altitude = match (amsl, agl) {
        (Some(_), Some(_)) => {
            return Err("both alt_amsl_m and alt_agl_m are given; allowed: one of them".into())
        }
        (Some(a), None) => Some(Altitude::AmslM(a)),
        (None, Some(g)) => Some(Altitude::AglM(g)),
        (None, None) => None,
    };
    match (lat, lon) {
        (Some(lat_deg), Some(lon_deg)) => {
            if let (Some(Altitude::AmslM(a)), Some(z)) = (altitude, z_m) {
                if (a - z).abs() > GEO_AGREEMENT_TOLERANCE_M {
                    return Err(format!(
                        "z_m = {z} and alt_amsl_m = {a} disagree; allowed: one of them, or equal values"
                    ));
                }
            }
            Ok(Some(GeoPosition {
                lat_deg,
                lon_deg,
                altitude,
            }))
        }
        (None, None) if altitude.is_some() => Err(
            "alt_amsl_m / alt_agl_m need lat_deg and lon_deg; allowed: z_m with x_m, y_m".into(),
        ),
        (None, None) => Ok(None),
        _ => Err("lat_deg and lon_deg must be given together".into()),
    }
}

impl TryFrom<PointRepr> for Point {
    type Error = String;
    fn try_from(r: PointRepr) -> Result<Point, String> {
        let geo = geo_of(r.lat_deg, r.lon_deg, r.alt_amsl_m, r.alt_agl_m, r.z_m)?;
        match geo {
            None => {
                let missing = |k: &str| {
                    format!("missing field `{k}` (or give lat_deg, lon_deg and alt_amsl_m or alt_agl_m)")
                };
                Ok(Point {
                    x_m: r.x_m.ok_or_else(|| missing("x_m"))?,
                    y_m: r.y_m.ok_or_else(|| missing("y_m"))?,
                    z_m: r.z_m.ok_or_else(|| missing("z_m"))?,
                    geo: None,
                })
            }
            Some(g) => {
                if g.altitude.is_none() && r.z_m.is_none() {
                    return Err(
                        "a geographic point needs an altitude: alt_amsl_m or alt_agl_m".into(),
                    );
                }
                let z = match g.altitude {
                    Some(Altitude::AmslM(a)) => a,
                    _ => r.z_m.unwrap_or(f64::NAN),
                };
                Ok(Point {
                    x_m: r.x_m.unwrap_or(f64::NAN),
                    y_m: r.y_m.unwrap_or(f64::NAN),
                    z_m: z,
                    geo: Some(g),
                })
            }
        }
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn alt_fields(g: &Option<GeoPosition>) -> (Option<f64>, Option<f64>) {
    match g.and_then(|g| g.altitude) {
        Some(Altitude::AmslM(a)) => (Some(a), None),
        Some(Altitude::AglM(h)) => (None, Some(h)),
        None => (None, None),
    }
}

impl From<Point> for PointRepr {
    fn from(p: Point) -> PointRepr {
        let (amsl, agl) = alt_fields(&p.geo);
        PointRepr {
            x_m: finite(p.x_m),
            y_m: finite(p.y_m),
            // Not repeated when it is the alt_amsl_m given.
            z_m: finite(p.z_m).filter(|z| amsl != Some(*z)),
            lat_deg: p.geo.map(|g| g.lat_deg),
            lon_deg: p.geo.map(|g| g.lon_deg),
            alt_amsl_m: amsl,
            alt_agl_m: agl,
        }
    }
}

impl TryFrom<SiteRepr> for Site {
    type Error = String;
    fn try_from(r: SiteRepr) -> Result<Site, String> {
        let geo = geo_of(r.lat_deg, r.lon_deg, r.alt_amsl_m, r.alt_agl_m, r.z_m)?;
        let z_m = match geo.and_then(|g| g.altitude) {
            Some(Altitude::AmslM(a)) => Some(a),
            _ => r.z_m,
        };
        match geo {
            None => {
                let missing = |k: &str| {
                    format!(
                        "site {:?}: missing field `{k}` (or give lat_deg and lon_deg)",
                        r.name
                    )
                };
                Ok(Site {
                    x_m: r.x_m.ok_or_else(|| missing("x_m"))?,
                    y_m: r.y_m.ok_or_else(|| missing("y_m"))?,
                    name: r.name,
                    z_m,
                    geo: None,
                })
            }
            Some(_) => Ok(Site {
                name: r.name,
                x_m: r.x_m.unwrap_or(f64::NAN),
                y_m: r.y_m.unwrap_or(f64::NAN),
                z_m,
                geo,
            }),
        }
    }
}

impl From<Site> for SiteRepr {
    fn from(s: Site) -> SiteRepr {
        let (amsl, agl) = alt_fields(&s.geo);
        SiteRepr {
            name: s.name,
            x_m: finite(s.x_m),
            y_m: finite(s.y_m),
            z_m: s.z_m.filter(|z| amsl != Some(*z)),
            lat_deg: s.geo.map(|g| g.lat_deg),
            lon_deg: s.geo.map(|g| g.lon_deg),
            alt_amsl_m: amsl,
            alt_agl_m: agl,
        }
    }
}

/// Checks a geographic position's ranges; `field` is e.g. `mission.depot`.
pub fn check_geo(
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
pub fn check_dem_terrain(file: &str, t: &Terrain) -> Result<(), ScenarioError> {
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

/// The scenario's local frame: the tangent plane at `place`.
pub fn local_frame(s: &Scenario, file: &str) -> Result<LocalFrame, ScenarioError> {
    LocalFrame::new(s.place.latitude_deg, s.place.longitude_deg).ok_or_else(|| {
        ScenarioError::value(
            file,
            "place.latitude_deg",
            s.place.latitude_deg,
            "a latitude from -89.9 to 89.9 (the origin of the local east-north-up frame)",
        )
    })
}

/// `rel` relative to the folder of the scenario `file` (unless absolute).
pub fn relative_to_scenario(file: &str, rel: &str) -> PathBuf {
    let base = Path::new(file).parent().unwrap_or(Path::new("."));
    if Path::new(rel).is_absolute() {
        PathBuf::from(rel)
    } else {
        base.join(rel)
    }
}

/// Rewrites the terrain files of `s` (`terrain.path`, `terrain.paths`) as
/// absolute paths, taken relative to the folder of `scenario_file`; paths
/// that do not exist are left as they are (the loader reports them).
pub fn absolutize_terrain_paths(s: &mut Scenario, scenario_file: Option<&Path>) {
    let base = scenario_file
        .and_then(|p| p.parent().map(Path::to_path_buf))
        .unwrap_or_default();
    let fix = |rel: &str| -> String {
        let joined = if Path::new(rel).is_absolute() {
            PathBuf::from(rel)
        } else {
            base.join(rel)
        };
        std::fs::canonicalize(&joined)
            .map(|a| a.display().to_string())
            .unwrap_or_else(|_| rel.to_string())
    };
    if let Some(p) = s.terrain.path.clone() {
        s.terrain.path = Some(fix(&p));
    }
    if let Some(ps) = s.terrain.paths.clone() {
        s.terrain.paths = Some(ps.iter().map(|p| fix(p)).collect());
    }
}

fn dem_error(file: &str, field: &str, shown: &str, e: dem::DemError) -> ScenarioError {
    ScenarioError::value(file, field, shown, format!("a usable DEM ({e})"))
}

/// Reads the scenario's DEM file(s) in their own CRS, voids filled or refused.
pub fn load_dem_raster(s: &Scenario, file: &str) -> Result<dem::GeoRaster, ScenarioError> {
    let t = &s.terrain;
    let policy = match t.voids.unwrap_or(VoidHandling::Fill) {
        VoidHandling::Fill => VoidPolicy::Fill,
        VoidHandling::Refuse => VoidPolicy::Refuse,
    };
    let rel = t.path.clone().unwrap_or_default();
    let shown = format!("{rel:?}");
    let mut raster = match t.source {
        TerrainSource::Geotiff => dem::geotiff::read_geotiff(&relative_to_scenario(file, &rel))
            .map_err(|e| dem_error(file, "terrain.path", &shown, e))?,
        TerrainSource::EsriAscii => {
            let crs = t.crs.as_deref().and_then(Crs::parse).ok_or_else(|| {
                ScenarioError::value(
                    file,
                    "terrain.crs",
                    format!("{:?}", t.crs),
                    "\"EPSG:4326\" or \"EPSG:326zz\"/\"EPSG:327zz\"",
                )
            })?;
            dem::esri::read_esri_dem(&relative_to_scenario(file, &rel), crs)
                .map_err(|e| dem_error(file, "terrain.path", &shown, e))?
        }
        TerrainSource::SrtmHgt => {
            let (field, list) = match &t.paths {
                Some(p) => ("terrain.paths", p.clone()),
                None => ("terrain.path", vec![rel.clone()]),
            };
            let paths: Vec<PathBuf> = list.iter().map(|p| relative_to_scenario(file, p)).collect();
            let refs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
            dem::srtm_hgt::read_srtm_tiles(&refs)
                .map_err(|e| dem_error(file, field, &format!("{list:?}"), e))?
        }
        TerrainSource::Synthetic => {
            return Err(ScenarioError::value(
                file,
                "terrain.source",
                "synthetic",
                "a DEM source (geotiff, srtm-hgt, esri-ascii)",
            ))
        }
    };
    raster
        .fill_voids(policy)
        .map_err(|e| dem_error(file, "terrain.voids", &format!("{:?}", t.voids), e))?;
    Ok(raster)
}

/// Loads a DEM terrain source and resamples it onto the local frame.
pub fn load_dem_terrain(s: &Scenario, file: &str) -> Result<HeightField, ScenarioError> {
    let raster = load_dem_raster(s, file)?;
    let frame = local_frame(s, file)?;
    let t = &s.terrain;
    let spec = LocalGridSpec {
        cell_size_m: t.cell_size_m,
        x_min_m: t.x_min_m,
        x_max_m: t.x_max_m,
        y_min_m: t.y_min_m,
        y_max_m: t.y_max_m,
    };
    dem::resample_to_local(&raster, &frame, &spec).map_err(|e| {
        ScenarioError::value(
            file,
            "terrain",
            format!(
                "{:?}",
                t.path.as_ref().or(t.paths.as_ref().and_then(|p| p.first()))
            ),
            format!("a DEM covering the local grid ({e})"),
        )
    })
}

/// True when some position of `s` is geographic.
pub fn has_geographic_positions(s: &Scenario) -> bool {
    s.mission.depot.geo.is_some() || s.sites.iter().any(|x| x.geo.is_some())
}

fn resolve_xy(
    frame: &LocalFrame,
    file: &str,
    field: &str,
    g: &GeoPosition,
    x: &mut f64,
    y: &mut f64,
) -> Result<(), ScenarioError> {
    let (px, py) = frame.to_local_xy(g.lat_deg, g.lon_deg);
    for (name, given, value) in [("x_m", *x, px), ("y_m", *y, py)] {
        if given.is_finite() && (given - value).abs() > GEO_AGREEMENT_TOLERANCE_M {
            return Err(ScenarioError::value(
                file,
                &format!("{field}.{name}"),
                given,
                format!(
                    "the value that lat_deg = {}, lon_deg = {} give ({value:.3} m), or leave it out",
                    g.lat_deg, g.lon_deg
                ),
            ));
        }
    }
    *x = px;
    *y = py;
    Ok(())
}

fn ground_at(
    terrain: &HeightField,
    file: &str,
    field: &str,
    x: f64,
    y: f64,
) -> Result<f64, ScenarioError> {
    terrain.height_at_m(x, y).ok_or_else(|| {
        let (x0, x1, y0, y1) = terrain.extent_m();
        ScenarioError::value(
            file,
            field,
            format!("({x:.1}, {y:.1}) m"),
            format!(
                "a position inside the terrain: x from {x0} to {x1} m and y from {y0} to {y1} m"
            ),
        )
    })
}

fn agreeing(file: &str, field: &str, given: Option<f64>, value: f64) -> Result<f64, ScenarioError> {
    match given {
        Some(z) if z.is_finite() && (z - value).abs() > GEO_AGREEMENT_TOLERANCE_M => {
            Err(ScenarioError::value(
                file,
                &format!("{field}.z_m"),
                z,
                format!(
                    "the altitude alt_agl_m gives ({value:.3} m above sea level), or leave it out"
                ),
            ))
        }
        _ => Ok(value),
    }
}

/// Computes `x_m`, `y_m` and `z_m` of every geographic position of `s` in its
/// local frame (altitudes above ground from `terrain`), and checks the depot
/// against the ceiling. Positions given in the frame are left unchanged.
pub fn resolve_positions(
    s: &mut Scenario,
    terrain: &HeightField,
    file: &str,
) -> Result<(), ScenarioError> {
    if !has_geographic_positions(s) {
        return Ok(());
    }
    let frame = local_frame(s, file)?;
    let d = &mut s.mission.depot;
    if let Some(g) = d.geo {
        resolve_xy(&frame, file, "mission.depot", &g, &mut d.x_m, &mut d.y_m)?;
        match g.altitude {
            Some(Altitude::AglM(h)) => {
                let ground = ground_at(terrain, file, "mission.depot", d.x_m, d.y_m)?;
                d.z_m = agreeing(file, "mission.depot", finite(d.z_m), ground + h)?;
            }
            Some(Altitude::AmslM(a)) => d.z_m = a,
            None => {}
        }
        if d.z_m > s.mission.ceiling_m {
            return Err(ScenarioError::value(
                file,
                "mission.depot.z_m",
                d.z_m,
                format!("at most mission.ceiling_m = {}", s.mission.ceiling_m),
            ));
        }
    }
    for (i, site) in s.sites.iter_mut().enumerate() {
        let Some(g) = site.geo else { continue };
        let field = format!("sites[{i}]");
        resolve_xy(&frame, file, &field, &g, &mut site.x_m, &mut site.y_m)?;
        match g.altitude {
            Some(Altitude::AglM(h)) => {
                let ground = ground_at(terrain, file, &field, site.x_m, site.y_m)?;
                site.z_m = Some(agreeing(file, &field, site.z_m, ground + h)?);
            }
            Some(Altitude::AmslM(a)) => site.z_m = Some(a),
            None => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat() -> HeightField {
        HeightField::from_fn(-5000.0, -5000.0, 100.0, 101, 101, |_, _| 250.0).unwrap()
    }

    #[test]
    fn geographic_depot_and_sites_resolve_in_the_frame() {
        let mut s = Scenario::paper();
        s.mission.depot = Point {
            x_m: f64::NAN,
            y_m: f64::NAN,
            z_m: f64::NAN,
            geo: Some(GeoPosition {
                lat_deg: s.place.latitude_deg,
                lon_deg: s.place.longitude_deg + 0.01,
                altitude: Some(Altitude::AglM(300.0)),
            }),
        };
        s.sites[0].geo = Some(GeoPosition {
            lat_deg: s.place.latitude_deg - 0.01,
            lon_deg: s.place.longitude_deg,
            altitude: None,
        });
        (s.sites[0].x_m, s.sites[0].y_m) = (f64::NAN, f64::NAN);
        s.mission.ceiling_m = 9000.0;
        resolve_positions(&mut s, &flat(), "f.toml").unwrap();
        // 0.01° of longitude at 33.87° S is N cos φ · 0.01° with N = a / sqrt(1 − e² sin² φ):
        // 6378137 / sqrt(0.997921) · 0.830304 · 1.745329e-4 = 925.25 m east (the tangent
        // plane shortens that by N cos φ (Δλ − sin Δλ), under a micrometre).
        assert!(
            (s.mission.depot.x_m - 925.25).abs() < 0.01,
            "{}",
            s.mission.depot.x_m
        );
        assert!(s.mission.depot.y_m.abs() < 0.1);
        assert_eq!(s.mission.depot.z_m, 550.0);
        // 0.01° of latitude is about M · 0.01° with M = a(1 − e²)/(1 − e² sin² φ)^1.5
        // = 6355250 m: 1109.20 m south (to the curvature's change over 1 km, < 0.05 m).
        assert!(
            (s.sites[0].y_m + 1109.20).abs() < 0.05,
            "{}",
            s.sites[0].y_m
        );
        // Resolving again (summary.json round trip) agrees with itself.
        let again = s.clone();
        resolve_positions(&mut s, &flat(), "f.toml").unwrap();
        assert_eq!(s, again);
        // A contradicting x_m is refused.
        s.mission.depot.x_m += 5.0;
        let e = resolve_positions(&mut s, &flat(), "f.toml").unwrap_err();
        assert!(e.to_string().contains("mission.depot.x_m"), "{e}");
    }

    #[test]
    fn representations_round_trip_and_refuse_mixtures() {
        let text = "lat_deg = 36.6\nlon_deg = -84.2\nalt_agl_m = 400.0\n";
        let p: Point = toml::from_str(text).unwrap();
        assert!(p.x_m.is_nan() && p.z_m.is_nan());
        assert_eq!(toml::to_string(&p).unwrap(), text);
        let p: Point =
            toml::from_str("lat_deg = 36.6\nlon_deg = -84.2\nalt_amsl_m = 900.0\n").unwrap();
        assert_eq!(p.z_m, 900.0);
        for bad in [
            "lat_deg = 36.6\nalt_amsl_m = 1.0\n",
            "lat_deg = 1.0\nlon_deg = 1.0\nalt_amsl_m = 1.0\nalt_agl_m = 1.0\n",
            "lat_deg = 1.0\nlon_deg = 1.0\n",
            "x_m = 1.0\ny_m = 1.0\n",
            "x_m = 1.0\ny_m = 1.0\nz_m = 1.0\nalt_agl_m = 3.0\n",
        ] {
            assert!(toml::from_str::<Point>(bad).is_err(), "{bad}");
        }
        let site: Site = toml::from_str("name = \"a\"\nlat_deg = 36.6\nlon_deg = -84.2\n").unwrap();
        assert!(site.x_m.is_nan() && site.z_m.is_none());
    }
}
