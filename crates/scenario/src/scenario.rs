//! The scenario file: everything a run depends on, as TOML.
//!
//! Every field is required except those documented as optional (such as
//! `aircraft.theta_max_deg`, `energy.reserve_wh`, a site's `z_m` and most of
//! `[planner]`); unknown fields are refused, so a typo never silently falls
//! back to a default.
//! [`Scenario::paper`] is the built-in scenario: the paper's Table 2 and
//! section 5 values over a synthetic mountain range (`docs/MODEL.md`).

use chrono::{DateTime, FixedOffset, NaiveDateTime};
use std::borrow::Cow;

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::defaults;
use crate::error::ScenarioError;
use solar_uav_world::geodesy::LocalFrame;
pub use solar_uav_world::synthetic::{Peak, Ridge};

/// A complete scenario: everything a run depends on, section by section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Where on Earth the mission flies (sun position).
    pub place: Place,
    /// When the mission starts.
    pub time: StartTime,
    /// The aircraft of Table 2.
    pub aircraft: Aircraft,
    /// Battery and irradiance.
    pub energy: Energy,
    /// The cloud layer of eq. (4).
    pub clouds: Clouds,
    /// The wind the UAV flies in (`model = "none"` when left out).
    #[serde(default, skip_serializing_if = "Wind::is_none")]
    pub wind: Wind,
    /// Depot, initial state, safety distance and visiting order.
    pub mission: Mission,
    /// The shape of every site's neighbourhood (eq. (2)).
    pub neighbourhood: NeighbourhoodSpec,
    /// Where the terrain comes from.
    pub terrain: Terrain,
    /// Parameters of the planner (section 4).
    pub planner: Planner,
    /// The sites to survey.
    pub sites: Vec<Site>,
}

/// Geographic place and time zone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Place {
    /// Latitude of the local frame's origin [deg], −89.9..89.9, north positive.
    pub latitude_deg: f64,
    /// Longitude of the local frame's origin [deg], −180..180, east positive.
    pub longitude_deg: f64,
    /// Offset of local time from UTC [h], −12..14, in quarter hours.
    pub utc_offset_h: f64,
}

/// Start of the mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StartTime {
    /// Local civil start time, `YYYY-MM-DDTHH:MM:SS` with an optional decimal
    /// fraction of a second (`…:SS.ssssss`, as a re-plan from the air writes it; no
    /// offset: the offset is `place.utc_offset_h`).
    pub start_local: String,
}

/// What eq. (8) does where it would be negative.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum NegativeThrust {
    /// Thrust floored at zero, `P_m ≥ 0` (default; see `docs/MODEL.md`).
    FloorAtZero,
    /// Eq. (8) as written: negative `P_m` recharges the battery.
    AsWritten,
}

/// The aircraft of Table 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Aircraft {
    /// η_m, motor efficiency [1], in (0, 1].
    pub motor_efficiency: f64,
    /// η_s, solar panel efficiency [1], in (0, 1].
    pub panel_efficiency: f64,
    /// A_w, wing area [m²].
    pub wing_area_m2: f64,
    /// A_s, solar panel area [m²].
    pub panel_area_m2: f64,
    /// W, weight [N].
    pub weight_n: f64,
    /// P_0, static (avionics) power [W].
    pub static_power_w: f64,
    /// V, airspeed [m/s].
    pub speed_m_s: f64,
    /// C_D0, parasitic drag coefficient [1].
    pub parasitic_drag_coefficient: f64,
    /// R_a, wing aspect ratio [1].
    pub aspect_ratio: f64,
    /// ε, Oswald efficiency factor [1], in (0, 1].
    pub oswald_efficiency: f64,
    /// ρ, air density [kg/m³] (constant, as in the paper).
    pub air_density_kg_m3: f64,
    /// U_max, bound on |μ| [deg/min].
    pub pitch_rate_max_deg_per_min: f64,
    /// Φ_max, bound on |φ| [deg], below 90.
    pub bank_max_deg: f64,
    /// n_μ, 1 to 50: the control set has 2n_μ+1 pitch rates.
    pub n_mu: u32,
    /// n_φ, 1 to 50: the control set has 2n_φ+1 bank angles.
    pub n_phi: u32,
    /// Optional bound on |θ| [deg], above 0 and below 90 (the paper has none; see `docs/MODEL.md`).
    #[serde(default = "crate::defaults::theta_max_deg")]
    pub theta_max_deg: f64,
    /// What the motor does where eq. (8) is negative.
    pub negative_thrust: NegativeThrust,
}

/// Battery and irradiance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Energy {
    /// E_max, battery capacity [Wh].
    pub e_max_wh: f64,
    /// E_0, initial energy [Wh], in (0, E_max].
    pub e0_wh: f64,
    /// Optional energy reserve [Wh], ≥ 0 and below `e0_wh`: (10e) becomes
    /// `E(t) ≥ reserve`; 0 is the paper's `E(t) > 0`.
    #[serde(default)]
    pub reserve_wh: f64,
    /// G, solar irradiance above the clouds [W/m²].
    pub irradiance_w_m2: f64,
}

/// The cloud layer of eq. (4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Clouds {
    /// `false` turns clouds off (cloud factor 1 everywhere).
    pub enabled: bool,
    /// Z_low, cloud base [m above sea level].
    pub z_low_m: f64,
    /// Z_up, cloud top [m above sea level], ≥ Z_low.
    pub z_up_m: f64,
    /// β_c, absorption coefficient [1/m].
    pub beta_c_per_m: f64,
    /// Where the cloud is: "layer" (the default: from `z_low_m` to `z_up_m`
    /// everywhere) or "grib2" (its base and top over the ground and in time
    /// from the forecast files at `paths`; β_c as above).
    #[serde(default, skip_serializing_if = "CloudSource::is_layer")]
    pub source: CloudSource,
    /// `source = "grib2"`: GRIB2 files with the cloud base and top heights
    /// (and the total cloud cover), relative to the scenario file.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub paths: Vec<String>,
}

/// Where the cloud of eq. (4) comes from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum CloudSource {
    /// One flat layer, `z_low_m` to `z_up_m`, everywhere and always.
    #[default]
    Layer,
    /// A forecast's cloud base and top per place and time (`paths`).
    Grib2,
}

impl CloudSource {
    /// True for the flat layer (the default).
    pub fn is_layer(&self) -> bool {
        *self == CloudSource::Layer
    }
}

/// Which wind the UAV flies in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum WindModel {
    /// Still air (eq. (1) as the paper has it).
    #[default]
    None,
    /// One wind everywhere and always: `speed_m_s`, `from_deg`.
    Constant,
    /// A profile in altitude: `layers`, the east and north components
    /// interpolated linearly in altitude and held beyond the ends.
    Layers,
    /// A forecast: the GRIB2 files at `paths` (u and v wind components).
    Grib2,
}

/// One layer of `wind.layers`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WindLayerSpec {
    /// Altitude above sea level [m].
    pub altitude_m: f64,
    /// Wind speed [m/s], ≥ 0.
    pub speed_m_s: f64,
    /// Direction the wind blows **from** [° clockwise from true north], 0–360.
    pub from_deg: f64,
}

/// The wind (`docs/MODEL.md`, "Wind"): ground velocity = air velocity of
/// eq. (1) + wind; directions are meteorological (blowing from, clockwise
/// from true north).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Wind {
    /// "none" (the default), "constant", "layers" or "grib2".
    #[serde(default)]
    pub model: WindModel,
    /// `model = "constant"`: wind speed [m/s], ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub speed_m_s: Option<f64>,
    /// `model = "constant"`: direction the wind blows from [° clockwise from true north], 0–360.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub from_deg: Option<f64>,
    /// `model = "layers"`: the profile, in any order of altitude.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub layers: Vec<WindLayerSpec>,
    /// `model = "grib2"`: GRIB2 files, relative to the scenario file.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub paths: Vec<String>,
}

impl Wind {
    /// True for still air (`model = "none"`).
    pub fn is_none(&self) -> bool {
        self.model == WindModel::None
    }
}

/// A point of the local ENU frame [m], optionally given by latitude and
/// longitude instead (`lat_deg`, `lon_deg` with `alt_amsl_m` or `alt_agl_m`):
/// then `x_m`, `y_m` (and `z_m`) are NaN until
/// [``solar_uav_setup::positions::resolve_positions``] computes them.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(try_from = "crate::repr::PointRepr", into = "crate::repr::PointRepr")]
pub struct Point {
    /// East [m].
    pub x_m: f64,
    /// North [m].
    pub y_m: f64,
    /// Up, above sea level [m].
    pub z_m: f64,
    /// The geographic position the file gave, if any.
    pub geo: Option<GeoPosition>,
}

/// Equal coordinates, where NaN (not yet resolved) equals NaN.
fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

impl PartialEq for Point {
    fn eq(&self, o: &Point) -> bool {
        same(self.x_m, o.x_m) && same(self.y_m, o.y_m) && same(self.z_m, o.z_m) && self.geo == o.geo
    }
}

impl PartialEq for Site {
    fn eq(&self, o: &Site) -> bool {
        self.name == o.name
            && same(self.x_m, o.x_m)
            && same(self.y_m, o.y_m)
            && self.z_m == o.z_m
            && self.geo == o.geo
    }
}

impl Point {
    /// A point of the local frame.
    pub fn xyz(x_m: f64, y_m: f64, z_m: f64) -> Point {
        Point {
            x_m,
            y_m,
            z_m,
            geo: None,
        }
    }
}

/// A WGS 84 position with an altitude above sea level or above the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoPosition {
    /// Latitude [deg], north positive.
    pub lat_deg: f64,
    /// Longitude [deg], east positive.
    pub lon_deg: f64,
    /// Altitude, if given this way.
    pub altitude: Option<Altitude>,
}

/// An altitude reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Altitude {
    /// Metres above mean sea level (`alt_amsl_m`).
    AmslM(f64),
    /// Metres above the terrain there (`alt_agl_m`).
    AglM(f64),
}

/// The initial heading ψ₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialHeading {
    /// Horizontal direction from the depot toward the first site in visiting order.
    TowardFirstSite,
    /// A fixed ψ₀ [deg], from east toward north (counter-clockwise).
    Degrees(f64),
}

impl Serialize for InitialHeading {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            InitialHeading::TowardFirstSite => s.serialize_str("toward-first-site"),
            InitialHeading::Degrees(d) => s.serialize_f64(*d),
        }
    }
}

impl<'de> Deserialize<'de> for InitialHeading {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = InitialHeading;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"toward-first-site\" or a heading ψ in degrees (from east, counter-clockwise)")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<InitialHeading, E> {
                if v == "toward-first-site" {
                    Ok(InitialHeading::TowardFirstSite)
                } else {
                    Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
                }
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<InitialHeading, E> {
                Ok(InitialHeading::Degrees(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<InitialHeading, E> {
                Ok(InitialHeading::Degrees(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<InitialHeading, E> {
                Ok(InitialHeading::Degrees(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

/// `"toward-first-site"` or a number, as [`InitialHeading`]'s `Deserialize` takes
/// them; the range is [`Scenario::validate`]'s.
impl JsonSchema for InitialHeading {
    fn schema_name() -> Cow<'static, str> {
        "InitialHeading".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "anyOf": [
                {
                    "description": "Horizontal direction from the depot toward the first site in visiting order.",
                    "type": "string",
                    "const": "toward-first-site"
                },
                {
                    "description": "A fixed heading ψ₀ [deg], from east toward north (counter-clockwise).",
                    "type": "number",
                    "minimum": -360.0,
                    "maximum": 360.0
                }
            ]
        })
    }
}

/// How the visiting order is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum VisitingOrder {
    /// Solve a TSP over Euclidean distances, as the paper does.
    Tsp,
    /// Visit the sites in the order of the file.
    Given,
    /// Among the shortest Euclidean orders (every order ranked up to 7
    /// sites), the one whose `fastest` tour finishes first.
    Fastest,
}

/// Depot, initial state, safety and order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    /// d_s, least Euclidean distance to the terrain (3) [m].
    pub safety_distance_m: f64,
    /// Top of the flight space X [m above sea level]: the paper's X is bounded; a real
    /// mission has an airspace ceiling. The built-in takes the cloud top (docs/MODEL.md).
    pub ceiling_m: f64,
    /// Initial heading ψ₀: "toward-first-site", or a heading [deg] from east,
    /// counter-clockwise, −360 to 360.
    pub initial_psi_deg: InitialHeading,
    /// Initial flight path angle θ₀ [deg], within ±`aircraft.theta_max_deg`.
    pub initial_theta_deg: f64,
    /// How the visiting order is chosen.
    pub visiting_order: VisitingOrder,
    /// Depot p₀, where the tour starts and ends: `x_m`, `y_m`, `z_m` in the local
    /// frame, or `lat_deg`, `lon_deg` with `alt_amsl_m` or `alt_agl_m`.
    pub depot: Point,
}

/// Neighbourhood shape name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeKind {
    /// Vertical cylinder, site at the centre of its bottom base.
    Cylinder,
    /// Sphere centred at the site.
    Sphere,
}

/// The neighbourhood of every site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NeighbourhoodSpec {
    /// Shape of every neighbourhood: "cylinder" or "sphere".
    pub shape: ShapeKind,
    /// Radius [m].
    pub radius_m: f64,
    /// Cylinder height above the site [m] (ignored for a sphere).
    pub height_m: f64,
}

/// Where the terrain comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TerrainSource {
    /// The deterministic synthetic range of `[terrain.synthetic]`.
    Synthetic,
    /// An ESRI ASCII grid at `terrain.path` (as `solar-uav terrain` writes),
    /// in the local frame [m]; or, with `terrain.crs`, in that CRS, resampled.
    EsriAscii,
    /// A GeoTIFF DEM at `terrain.path` (EPSG:4326 or UTM), resampled onto the local frame.
    Geotiff,
    /// SRTM `.hgt` tiles at `terrain.paths` (or one at `terrain.path`), resampled.
    SrtmHgt,
}

/// What to do with a DEM's interior voids (nodata surrounded by data; nodata
/// reaching the DEM's edge is outside its data, never filled: nothing is
/// flown within d_s of it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum VoidHandling {
    /// Fill each interior void with the mean of its non-void neighbours, in passes (docs/MODEL.md).
    Fill,
    /// Refuse a DEM with any interior void.
    Refuse,
}

/// Which part of a resampled DEM is the flight space.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TerrainRegion {
    /// The mission's region (the default): the bounding box of the depot and
    /// the sites plus `terrain.region_margin_m`; the terrain grid reaches
    /// further up-sun as far as terrain can shade the region (docs/MODEL.md).
    #[default]
    Mission,
    /// The whole DEM (or `terrain.x_min_m` … `y_max_m`).
    Dem,
}

impl TerrainRegion {
    /// The scenario's words for it.
    pub fn as_str(&self) -> &'static str {
        match self {
            TerrainRegion::Mission => "mission",
            TerrainRegion::Dem => "dem",
        }
    }
}

/// Terrain source and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Terrain {
    /// Which source: "synthetic", "esri-ascii", "geotiff" or "srtm-hgt".
    pub source: TerrainSource,
    /// File for file sources, relative to the scenario file.
    // On the `Option` fields, `schemars(with)` gives the schema of the value
    // alone: TOML has no null, an absent field is `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "String")]
    pub path: Option<String>,
    /// Parameters of the synthetic range (required when `source = "synthetic"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "SyntheticTerrain")]
    pub synthetic: Option<SyntheticTerrain>,
    /// Several DEM tiles side by side (`srtm-hgt`), relative to the scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Vec<String>")]
    pub paths: Option<Vec<String>>,
    /// CRS of an `esri-ascii` grid ("EPSG:4326" or "EPSG:326zz"/"EPSG:327zz");
    /// absent: the grid is in the local frame [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "String")]
    pub crs: Option<String>,
    /// DEM voids inside the data: "fill" (default) or "refuse"; nodata reaching the DEM's edge
    /// is outside the flight space either way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "VoidHandling")]
    pub voids: Option<VoidHandling>,
    /// Spacing of the local grid a DEM is resampled onto [m]; default: the DEM's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub cell_size_m: Option<f64>,
    /// West edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub x_min_m: Option<f64>,
    /// East edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub x_max_m: Option<f64>,
    /// South edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub y_min_m: Option<f64>,
    /// North edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub y_max_m: Option<f64>,
    /// The flight space of a resampled DEM: "mission" (the bounding
    /// box of the depot and the sites plus `terrain.region_margin_m`) or
    /// "dem" (the whole DEM).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "TerrainRegion")]
    pub region: Option<TerrainRegion>,
    /// Margin around the depot's and the sites' bounding box that the mission's
    /// region adds on every side [m] (clipped to the DEM).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub region_margin_m: Option<f64>,
}

impl Terrain {
    /// A terrain source with only `source`, `path` and `synthetic` set.
    pub fn basic(
        source: TerrainSource,
        path: Option<String>,
        synthetic: Option<SyntheticTerrain>,
    ) -> Terrain {
        Terrain {
            source,
            path,
            synthetic,
            paths: None,
            crs: None,
            voids: None,
            cell_size_m: None,
            x_min_m: None,
            x_max_m: None,
            y_min_m: None,
            y_max_m: None,
            region: None,
            region_margin_m: None,
        }
    }

    /// `terrain.region`, its default when absent.
    pub fn region_or_default(&self) -> TerrainRegion {
        self.region.unwrap_or_default()
    }

    /// `terrain.region_margin_m`, its default when absent [m].
    pub fn region_margin_or_default_m(&self) -> f64 {
        self.region_margin_m
            .unwrap_or(crate::defaults::REGION_MARGIN_M)
    }
}

/// Parameters of the deterministic synthetic mountain range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SyntheticTerrain {
    /// West edge [m].
    pub x_min_m: f64,
    /// South edge [m].
    pub y_min_m: f64,
    /// East–west extent [m].
    pub width_m: f64,
    /// North–south extent [m].
    pub depth_m: f64,
    /// Grid spacing [m].
    pub cell_size_m: f64,
    /// Height of the plain the range stands on [m above sea level].
    pub base_height_m: f64,
    /// Amplitude of the fractal roughness [m].
    pub noise_amplitude_m: f64,
    /// Wavelength of the roughness's first octave [m].
    pub noise_wavelength_m: f64,
    /// Seed of the roughness.
    pub seed: u64,
    /// Gaussian peaks on the plain (none if omitted).
    #[serde(default)]
    pub peaks: Vec<Peak>,
    /// Ridges with a Gaussian cross-section (none if omitted).
    #[serde(default)]
    pub ridges: Vec<Ridge>,
}

/// Planner parameters (section 4 and Table 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Planner {
    /// δ, duration of one tree edge [s], above 0 and at most 3600.
    pub delta_s: f64,
    /// K, random samples per tree.
    pub k: u64,
    /// Seed of every random stream.
    pub seed: u64,
    /// Probability that a sample is drawn inside the leg's goal neighbourhood, from 0
    /// (inclusive) to 1 (exclusive).
    pub goal_bias: f64,
    /// Lowest altitude samples are drawn at [m]; default: the lowest neighbourhood top or the depot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub sample_z_min_m: Option<f64>,
    /// Highest altitude samples are drawn at [m]; default: 500 m above the cloud top (or above
    /// the highest neighbourhood top without clouds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub sample_z_max_m: Option<f64>,
    /// Optional sampling margin [m], > 0: each leg draws its uniform samples only within this
    /// margin of the box spanning the leg's start and its goal neighbourhood
    /// (clipped to the terrain); absent: the whole terrain, as the paper. For
    /// many short legs over a large area (docs/PLANNER.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    pub leg_sample_margin_m: Option<f64>,
    /// Optional planning horizon [h], above 0 and at most 48: no tree vertex later than
    /// this after the start.
    #[serde(default = "crate::defaults::horizon_h")]
    pub horizon_h: f64,
    /// Optional energy margin the planner keeps above the reserve [Wh], ≥ 0, so that
    /// the independent check (other shadow and integration) still finds E above it.
    #[serde(default = "crate::defaults::energy_margin_wh")]
    pub energy_margin_wh: f64,
    /// Optional SuitableInput tolerance [m], ≥ 0: the controls ending within this of
    /// the best are compared by energy.
    #[serde(default = "crate::defaults::suitable_tolerance_m")]
    pub suitable_tolerance_m: f64,
    /// Optional Reachable position tolerance [m], above 0.
    #[serde(default = "crate::defaults::connect_position_tolerance_m")]
    pub connect_position_tolerance_m: f64,
    /// Optional Reachable heading tolerance [deg], above 0 and below 180.
    #[serde(default = "crate::defaults::connect_heading_tolerance_deg")]
    pub connect_heading_tolerance_deg: f64,
    /// Optional near-radius factor γ [m], above 0: the near radius is
    /// r = min(r_max, γ (ln n / n)^(1/3)).
    #[serde(default = "crate::defaults::near_gamma_m")]
    pub near_gamma_m: f64,
    /// Optional near-radius cap r_max [m], above 0.
    #[serde(default = "crate::defaults::near_radius_max_m")]
    pub near_radius_max_m: f64,
    /// Optional largest subtree one rewire may re-propagate [vertices], 1 to 1 000 000.
    #[serde(default = "crate::defaults::rewire_subtree_limit")]
    pub rewire_subtree_limit: u64,
}

impl Planner {
    /// The paper's planner settings (δ = 2 min, K = 5000) with this project's defaults.
    pub fn paper(seed: u64) -> Planner {
        Planner {
            delta_s: defaults::PAPER_DELTA_S,
            k: defaults::PAPER_K,
            seed,
            goal_bias: defaults::PAPER_GOAL_BIAS,
            sample_z_min_m: None,
            sample_z_max_m: None,
            leg_sample_margin_m: None,
            horizon_h: defaults::horizon_h(),
            energy_margin_wh: defaults::energy_margin_wh(),
            suitable_tolerance_m: defaults::suitable_tolerance_m(),
            connect_position_tolerance_m: defaults::connect_position_tolerance_m(),
            connect_heading_tolerance_deg: defaults::connect_heading_tolerance_deg(),
            near_gamma_m: defaults::near_gamma_m(),
            near_radius_max_m: defaults::near_radius_max_m(),
            rewire_subtree_limit: defaults::rewire_subtree_limit(),
        }
    }
}

/// A site to survey, in the local frame or (`lat_deg`, `lon_deg`, optional
/// `alt_amsl_m` or `alt_agl_m`) geographically: then `x_m`, `y_m` are NaN
/// until [``solar_uav_setup::positions::resolve_positions``] computes them.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "crate::repr::SiteRepr", into = "crate::repr::SiteRepr")]
pub struct Site {
    /// Unique name.
    pub name: String,
    /// East [m].
    pub x_m: f64,
    /// North [m].
    pub y_m: f64,
    /// Optional altitude [m above sea level]; the terrain height if omitted.
    pub z_m: Option<f64>,
    /// The geographic position the file gave, if any.
    pub geo: Option<GeoPosition>,
}

impl Scenario {
    /// Parses a scenario from TOML text. `file` names the source in errors.
    /// Syntax and type errors only: call [`Scenario::validate`] for values.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
        let deserializer = toml::Deserializer::parse(text)
            .map_err(|e| ScenarioError::parse(file, text, "", &e))?;
        serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let path = e.path().to_string();
            let path = if path == "." { String::new() } else { path };
            ScenarioError::parse(file, text, &path, e.inner())
        })
    }

    /// Parses and validates (see [`Scenario::validate`]).
    pub fn from_toml_str_validated(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
        let s = Self::from_toml_str(text, file)?;
        s.validate(file)?;
        Ok(s)
    }

    /// The scenario as TOML, with a comment beside each field giving its
    /// symbol and unit. Parsing the result gives back an equal scenario.
    pub fn to_toml_string(&self) -> String {
        crate::annotate::annotate_scenario_toml(&self.to_plain_toml_string())
    }

    /// The scenario as TOML without comments: the same values as
    /// [`Scenario::to_toml_string`], for fingerprints that must not change
    /// when only the comments do.
    pub fn to_plain_toml_string(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises to TOML")
    }

    /// The mission start as an instant with the local offset.
    pub fn start_time(&self) -> Result<DateTime<FixedOffset>, ScenarioError> {
        let offset = utc_offset(self.place.utc_offset_h).ok_or_else(|| {
            ScenarioError::value(
                "",
                "place.utc_offset_h",
                self.place.utc_offset_h,
                "a UTC offset in hours from -12 to 14, in quarter hours",
            )
        })?;
        // `%.f`: an optional fraction of a second (nothing when there is none).
        let naive = NaiveDateTime::parse_from_str(&self.time.start_local, "%Y-%m-%dT%H:%M:%S%.f")
            .map_err(|_| {
                ScenarioError::value(
                    "",
                    "time.start_local",
                    format!("{:?}", self.time.start_local),
                    "a local date and time YYYY-MM-DDTHH:MM:SS, optionally with a fraction of a second (the offset is place.utc_offset_h)",
                )
            })?;
        naive.and_local_timezone(offset).single().ok_or_else(|| {
            ScenarioError::value(
                "",
                "time.start_local",
                format!("{:?}", self.time.start_local),
                "a representable local time",
            )
        })
    }

    /// The scenario's local frame: the tangent plane at `place`.
    pub fn local_frame(&self, file: &str) -> Result<LocalFrame, ScenarioError> {
        LocalFrame::new(self.place.latitude_deg, self.place.longitude_deg).ok_or_else(|| {
            ScenarioError::value(
                file,
                "place.latitude_deg",
                self.place.latitude_deg,
                "a latitude from -89.9 to 89.9 (the origin of the local east-north-up frame)",
            )
        })
    }

    /// True when the depot or some site is given as latitude/longitude.
    pub fn has_geographic_positions(&self) -> bool {
        self.mission.depot.geo.is_some() || self.sites.iter().any(|x| x.geo.is_some())
    }
}

/// A `FixedOffset` for an offset in hours, if it is in −12..14 and a whole number of quarter hours.
pub fn utc_offset(hours: f64) -> Option<FixedOffset> {
    if !hours.is_finite() || !(-12.0..=14.0).contains(&hours) {
        return None;
    }
    let quarters = hours * 4.0;
    if (quarters - quarters.round()).abs() > 1e-9 {
        return None;
    }
    FixedOffset::east_opt((quarters.round() as i32) * 900)
}
