//! The scenario's terrain: generated (the synthetic range) or read from DEM
//! files (GeoTIFF, SRTM `.hgt`, ESRI ASCII) and resampled onto the local
//! frame. Files are taken relative to the scenario file's folder.

use std::path::{Path, PathBuf};

use solar_uav_scenario::{Scenario, ScenarioError, TerrainSource, VoidHandling};
use solar_uav_world::dem::{self, Crs, LocalGridSpec, VoidPolicy};
use solar_uav_world::height_field::HeightField;

use crate::region::{self, Rect};

pub use crate::synthetic::synthetic_range;

/// Loads or generates the scenario's terrain. `file` is the scenario's path
/// (file sources are relative to its folder) or `<built-in>`.
pub fn load_terrain(scenario: &Scenario, file: &str) -> Result<HeightField, ScenarioError> {
    match scenario.terrain.source {
        TerrainSource::Synthetic => {
            let s = scenario.terrain.synthetic.as_ref().ok_or_else(|| {
                ScenarioError::value(
                    file,
                    "terrain.synthetic",
                    "missing",
                    "a [terrain.synthetic] table",
                )
            })?;
            synthetic_range(s)
                .generate_height_field()
                .map_err(|e| ScenarioError::value(file, "terrain.synthetic", "(the range)", e))
        }
        TerrainSource::Geotiff | TerrainSource::SrtmHgt => load_dem_terrain(scenario, file),
        TerrainSource::EsriAscii if scenario.terrain.crs.is_some() => {
            load_dem_terrain(scenario, file)
        }
        TerrainSource::EsriAscii => {
            let rel = scenario.terrain.path.clone().unwrap_or_default();
            let path = relative_to_scenario(file, &rel);
            let f = std::fs::File::open(&path).map_err(|e| {
                ScenarioError::value(
                    file,
                    "terrain.path",
                    format!("{:?}", rel),
                    format!("a readable ESRI ASCII grid ({}: {e})", path.display()),
                )
            })?;
            solar_uav_world::esri_ascii::read_esri_ascii(std::io::BufReader::new(f)).map_err(|e| {
                ScenarioError::value(
                    file,
                    "terrain.path",
                    format!("{:?}", rel),
                    format!("a valid ESRI ASCII grid ({}: {e})", path.display()),
                )
            })
        }
    }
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

/// Rewrites the files of `s` (`terrain.path`, `terrain.paths`, `wind.paths`,
/// `clouds.paths`) as
/// absolute paths, taken relative to the folder of `scenario_file`; paths
/// that do not exist are left as they are (the loader reports them).
pub fn absolutize_file_paths(s: &mut Scenario, scenario_file: Option<&Path>) {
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
    s.wind.paths = s.wind.paths.iter().map(|p| fix(p)).collect();
    s.clouds.paths = s.clouds.paths.iter().map(|p| fix(p)).collect();
}

fn dem_error(file: &str, field: &str, shown: &str, e: dem::DemError) -> ScenarioError {
    ScenarioError::value(file, field, shown, format!("a usable DEM ({e})"))
}

/// Reads the scenario's DEM file(s) in their own CRS, interior voids filled
/// or refused (`terrain.voids`); nodata reaching the DEM's edge stays without
/// data (outside the flight space).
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
    // The value as the scenario spells it (the default when the field is absent).
    let voids_shown = match t.voids.unwrap_or(VoidHandling::Fill) {
        VoidHandling::Fill => "\"fill\"",
        VoidHandling::Refuse => "\"refuse\"",
    };
    raster
        .fill_voids(policy)
        .map_err(|e| dem_error(file, "terrain.voids", voids_shown, e))?;
    Ok(raster)
}

/// A scenario's terrain as loaded.
pub struct LoadedTerrain {
    /// The terrain grid.
    pub field: HeightField,
    /// The flight space's horizontal bounds when it is smaller than the grid
    /// (a DEM planned in the mission's region): `(x_min, x_max, y_min, y_max)` [m].
    pub flight_region_m: Option<Rect>,
    /// The grid spacing chosen [m] when the memory budget made it coarser
    /// than the DEM's own (to be recorded as `terrain.cell_size_m`).
    pub coarsened_cell_size_m: Option<f64>,
    /// One line for standard error saying why the spacing was coarsened.
    pub note: Option<String>,
    /// The grid's nodes without terrain data (row-major, `true` without),
    /// where the DEM's nodata outside its data region reaches; `None` when
    /// every node has data.
    pub no_data_nodes: Option<Vec<bool>>,
}

/// Loads or generates the scenario's terrain, a DEM over the mission's
/// region ([`crate::region`]) at a spacing that fits `budget_mb` MiB when a
/// budget is given (else at the DEM's own spacing or `terrain.cell_size_m`).
pub fn load_terrain_within(
    scenario: &Scenario,
    file: &str,
    budget_mb: Option<u64>,
) -> Result<LoadedTerrain, ScenarioError> {
    let resampled = match scenario.terrain.source {
        TerrainSource::Geotiff | TerrainSource::SrtmHgt => true,
        TerrainSource::EsriAscii => scenario.terrain.crs.is_some(),
        TerrainSource::Synthetic => false,
    };
    if !resampled {
        return Ok(LoadedTerrain {
            field: load_terrain(scenario, file)?,
            flight_region_m: None,
            coarsened_cell_size_m: None,
            note: None,
            no_data_nodes: None,
        });
    }
    load_dem_terrain_within(scenario, file, budget_mb)
}

/// Loads a DEM terrain source and resamples it onto the local frame (over
/// the mission's region by default).
pub fn load_dem_terrain(s: &Scenario, file: &str) -> Result<HeightField, ScenarioError> {
    load_dem_terrain_within(s, file, None).map(|t| t.field)
}

fn load_dem_terrain_within(
    s: &Scenario,
    file: &str,
    budget_mb: Option<u64>,
) -> Result<LoadedTerrain, ScenarioError> {
    let raster = load_dem_raster(s, file)?;
    let frame = s.local_frame(file)?;
    let t = &s.terrain;
    let inputs = region::layout_inputs(s, file, &raster, &frame)?;
    let (layout, note) = region::choose_layout(s, file, &inputs, budget_mb)?;
    let coarsened = (t.cell_size_m.is_none() && layout.cell_size_m != inputs.native_cell_m)
        .then_some(layout.cell_size_m);
    let spec = if layout.mission {
        let (x0, _, y0, _) = layout.grid_m;
        let c = layout.cell_size_m;
        // Half a cell beyond the last node: the resampler counts whole cells.
        LocalGridSpec {
            cell_size_m: Some(c),
            x_min_m: Some(x0),
            x_max_m: Some(x0 + (layout.ncols as f64 - 0.5) * c),
            y_min_m: Some(y0),
            y_max_m: Some(y0 + (layout.nrows as f64 - 0.5) * c),
        }
    } else {
        LocalGridSpec {
            cell_size_m: t.cell_size_m.or(coarsened),
            x_min_m: t.x_min_m,
            x_max_m: t.x_max_m,
            y_min_m: t.y_min_m,
            y_max_m: t.y_max_m,
        }
    };
    let resampled =
        dem::resample_to_local_marking_no_data(&raster, &frame, &spec).map_err(|e| {
            ScenarioError::value(
                file,
                "terrain",
                format!(
                    "{:?}",
                    t.path.as_ref().or(t.paths.as_ref().and_then(|p| p.first()))
                ),
                format!("a DEM covering the local grid ({e})"),
            )
        })?;
    Ok(LoadedTerrain {
        field: resampled.field,
        flight_region_m: layout.flight_region(),
        coarsened_cell_size_m: coarsened,
        note,
        no_data_nodes: resampled.no_data_nodes,
    })
}
