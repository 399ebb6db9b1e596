//! The scenario file: everything a run depends on, as TOML.
//!
//! Every field is required except those documented as optional
//! (`aircraft.theta_max_deg`, `energy.reserve_wh`, a site's `z_m`); unknown
//! fields are refused, so a typo never silently falls back to a default.
//! [`Scenario::paper`] is the built-in scenario: the paper's Table 2 and
//! section 5 values over a synthetic mountain range (`docs/MODEL.md`).

use chrono::{DateTime, FixedOffset, NaiveDateTime};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{ScenarioError, Shown};

/// A complete scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Place {
    /// Latitude of the local frame's origin [deg], −90..90, north positive.
    pub latitude_deg: f64,
    /// Longitude of the local frame's origin [deg], −180..180, east positive.
    pub longitude_deg: f64,
    /// Offset of local time from UTC [h], −12..14, in quarter hours.
    pub utc_offset_h: f64,
}

/// Start of the mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartTime {
    /// Local civil start time, `YYYY-MM-DDTHH:MM:SS` (no offset: the offset is
    /// `place.utc_offset_h`).
    pub start_local: String,
}

/// What eq. (8) does where it would be negative.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NegativeThrust {
    /// Thrust floored at zero, `P_m ≥ 0` (default; see `docs/MODEL.md`).
    FloorAtZero,
    /// Eq. (8) as written: negative `P_m` recharges the battery.
    AsWritten,
}

/// The aircraft of Table 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// n_μ ≥ 1: the control set has 2n_μ+1 pitch rates.
    pub n_mu: u32,
    /// n_φ ≥ 1: the control set has 2n_φ+1 bank angles.
    pub n_phi: u32,
    /// Optional bound on |θ| [deg]; 10° if omitted (the paper has none; see `docs/MODEL.md`).
    #[serde(default = "default_theta_max_deg")]
    pub theta_max_deg: f64,
    /// What the motor does where eq. (8) is negative.
    pub negative_thrust: NegativeThrust,
}

/// The default bound on |θ| [deg].
pub const DEFAULT_THETA_MAX_DEG: f64 = 10.0;

fn default_theta_max_deg() -> f64 {
    DEFAULT_THETA_MAX_DEG
}

/// Battery and irradiance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Energy {
    /// E_max, battery capacity [Wh].
    pub e_max_wh: f64,
    /// E_0, initial energy [Wh], in (0, E_max].
    pub e0_wh: f64,
    /// Optional energy reserve [Wh]: (10e) becomes `E(t) ≥ reserve` (0 if omitted,
    /// meaning the paper's `E(t) > 0`).
    #[serde(default)]
    pub reserve_wh: f64,
    /// G, solar irradiance above the clouds [W/m²].
    pub irradiance_w_m2: f64,
}

/// The cloud layer of eq. (4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
}

/// A point of the local ENU frame [m], optionally given by latitude and
/// longitude instead (`lat_deg`, `lon_deg` with `alt_amsl_m` or `alt_agl_m`):
/// then `x_m`, `y_m` (and `z_m`) are NaN until
/// [`crate::geography::resolve_positions`] computes them.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(
    try_from = "crate::geography::PointRepr",
    into = "crate::geography::PointRepr"
)]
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

/// How the visiting order is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VisitingOrder {
    /// Solve a TSP over Euclidean distances, as the paper does.
    Tsp,
    /// Visit the sites in the order of the file.
    Given,
}

/// Depot, initial state, safety and order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    /// d_s, least Euclidean distance to the terrain (3) [m].
    pub safety_distance_m: f64,
    /// Top of the flight space X [m above sea level]: the paper's X is bounded; a real
    /// mission has an airspace ceiling. The built-in takes the cloud top (docs/MODEL.md).
    pub ceiling_m: f64,
    /// Initial heading ψ₀.
    pub initial_psi_deg: InitialHeading,
    /// Initial flight path angle θ₀ [deg].
    pub initial_theta_deg: f64,
    /// How the visiting order is chosen.
    pub visiting_order: VisitingOrder,
    /// Depot p₀, where the tour starts and ends.
    pub depot: Point,
}

/// Neighbourhood shape name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeKind {
    /// Vertical cylinder, site at the centre of its bottom base.
    Cylinder,
    /// Sphere centred at the site.
    Sphere,
}

/// The neighbourhood of every site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeighbourhoodSpec {
    /// Shape.
    pub shape: ShapeKind,
    /// Radius [m].
    pub radius_m: f64,
    /// Cylinder height above the site [m] (ignored for a sphere).
    pub height_m: f64,
}

/// Where the terrain comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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

/// What to do with DEM voids.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VoidHandling {
    /// Fill each void with the mean of its non-void neighbours, in passes (docs/MODEL.md).
    Fill,
    /// Refuse a DEM with any void.
    Refuse,
}

/// Terrain source and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Terrain {
    /// Which source.
    pub source: TerrainSource,
    /// File for file sources, relative to the scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Parameters of the synthetic range (required when `source = "synthetic"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub synthetic: Option<SyntheticTerrain>,
    /// Several DEM tiles side by side (`srtm-hgt`), relative to the scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paths: Option<Vec<String>>,
    /// CRS of an `esri-ascii` grid ("EPSG:4326" or "EPSG:326zz"/"EPSG:327zz");
    /// absent: the grid is in the local frame [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crs: Option<String>,
    /// DEM voids: "fill" (default) or "refuse".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub voids: Option<VoidHandling>,
    /// Spacing of the local grid a DEM is resampled onto [m]; default: the DEM's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_size_m: Option<f64>,
    /// West edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_min_m: Option<f64>,
    /// East edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_max_m: Option<f64>,
    /// South edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_min_m: Option<f64>,
    /// North edge of the local grid [m]; default: as far as the DEM reaches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_max_m: Option<f64>,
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
        }
    }
}

/// A Gaussian peak of the synthetic range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeakSpec {
    /// East of the summit [m].
    pub x_m: f64,
    /// North of the summit [m].
    pub y_m: f64,
    /// Height above the base [m].
    pub height_m: f64,
    /// Gaussian radius σ [m].
    pub radius_m: f64,
}

/// A Gaussian-profile ridge along a segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RidgeSpec {
    /// Start of the crest line, east [m].
    pub x0_m: f64,
    /// Start of the crest line, north [m].
    pub y0_m: f64,
    /// End of the crest line, east [m].
    pub x1_m: f64,
    /// End of the crest line, north [m].
    pub y1_m: f64,
    /// Crest height above the base [m].
    pub height_m: f64,
    /// Gaussian half-width σ across the crest [m].
    pub half_width_m: f64,
}

/// Parameters of the deterministic synthetic mountain range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// Peaks.
    #[serde(default)]
    pub peaks: Vec<PeakSpec>,
    /// Ridges.
    #[serde(default)]
    pub ridges: Vec<RidgeSpec>,
}

/// Planner parameters (section 4 and Table 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Planner {
    /// δ, duration of one tree edge [s].
    pub delta_s: f64,
    /// K, random samples per tree.
    pub k: u64,
    /// Seed of every random stream.
    pub seed: u64,
    /// Probability that a sample is drawn inside the leg's goal neighbourhood, in [0, 1).
    pub goal_bias: f64,
    /// Lowest altitude samples are drawn at [m]; default: the lowest neighbourhood top or the depot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_z_min_m: Option<f64>,
    /// Highest altitude samples are drawn at [m]; default: 500 m above the cloud top (or above
    /// the highest neighbourhood top without clouds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_z_max_m: Option<f64>,
    /// Optional [m], > 0: each leg draws its uniform samples only within this
    /// margin of the box spanning the leg's start and its goal neighbourhood
    /// (clipped to the terrain); absent: the whole terrain, as the paper. For
    /// many short legs over a large area (docs/PLANNER.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leg_sample_margin_m: Option<f64>,
    /// No tree vertex later than this after the start [h]; (0, 48], default 10.
    #[serde(default = "default_horizon_h")]
    pub horizon_h: f64,
    /// Energy margin the planner keeps above the reserve [Wh], so that the independent
    /// check (other shadow and integration) still finds E above it; ≥ 0, default 0.2.
    #[serde(default = "default_energy_margin_wh")]
    pub energy_margin_wh: f64,
    /// SuitableInput compares by energy the controls ending within this of the best [m];
    /// ≥ 0, default 10 (well under the ±31 m a pitch-rate step moves the end of an edge).
    #[serde(default = "default_suitable_tolerance_m")]
    pub suitable_tolerance_m: f64,
    /// Reachable: position tolerance [m]; > 0, default 100.
    #[serde(default = "default_connect_position_tolerance_m")]
    pub connect_position_tolerance_m: f64,
    /// Reachable: heading tolerance [deg]; > 0, default 3.
    #[serde(default = "default_connect_heading_tolerance_deg")]
    pub connect_heading_tolerance_deg: f64,
    /// Near radius γ of r = min(r_max, γ (ln n / n)^(1/3)) [m]; > 0, default 3000.
    #[serde(default = "default_near_gamma_m")]
    pub near_gamma_m: f64,
    /// Near radius cap r_max [m]; > 0, default 800.
    #[serde(default = "default_near_radius_max_m")]
    pub near_radius_max_m: f64,
    /// Largest subtree one rewire may re-propagate; ≥ 1, default 256.
    #[serde(default = "default_rewire_subtree_limit")]
    pub rewire_subtree_limit: u64,
}

fn default_horizon_h() -> f64 {
    10.0
}
fn default_energy_margin_wh() -> f64 {
    0.2
}
fn default_suitable_tolerance_m() -> f64 {
    10.0
}
fn default_connect_position_tolerance_m() -> f64 {
    100.0
}
fn default_connect_heading_tolerance_deg() -> f64 {
    3.0
}
fn default_near_gamma_m() -> f64 {
    3000.0
}
fn default_near_radius_max_m() -> f64 {
    800.0
}
fn default_rewire_subtree_limit() -> u64 {
    256
}

impl Planner {
    /// The paper's planner settings (δ = 2 min, K = 5000) with this project's defaults.
    pub fn paper(seed: u64) -> Planner {
        Planner {
            delta_s: 120.0,
            k: 5000,
            seed,
            goal_bias: 0.15,
            sample_z_min_m: None,
            sample_z_max_m: None,
            leg_sample_margin_m: None,
            horizon_h: default_horizon_h(),
            energy_margin_wh: default_energy_margin_wh(),
            suitable_tolerance_m: default_suitable_tolerance_m(),
            connect_position_tolerance_m: default_connect_position_tolerance_m(),
            connect_heading_tolerance_deg: default_connect_heading_tolerance_deg(),
            near_gamma_m: default_near_gamma_m(),
            near_radius_max_m: default_near_radius_max_m(),
            rewire_subtree_limit: default_rewire_subtree_limit(),
        }
    }
}

/// A site to survey, in the local frame or (`lat_deg`, `lon_deg`, optional
/// `alt_amsl_m` or `alt_agl_m`) geographically: then `x_m`, `y_m` are NaN
/// until [`crate::geography::resolve_positions`] computes them.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(
    try_from = "crate::geography::SiteRepr",
    into = "crate::geography::SiteRepr"
)]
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
        let plain = toml::to_string(self).expect("a scenario always serialises to TOML");
        crate::annotate::annotate_scenario_toml(&plain)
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
        let naive = NaiveDateTime::parse_from_str(&self.time.start_local, "%Y-%m-%dT%H:%M:%S")
            .map_err(|_| {
                ScenarioError::value(
                    "",
                    "time.start_local",
                    format!("{:?}", self.time.start_local),
                    "a local date and time YYYY-MM-DDTHH:MM:SS (the offset is place.utc_offset_h)",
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

    /// Checks every value against its allowed range. Terrain-dependent checks
    /// (sites inside the terrain and above it, depot clearance) are made when
    /// the world is built ([`crate::world::build_world`]).
    pub fn validate(&self, file: &str) -> Result<(), ScenarioError> {
        let v = Checker { file };
        // place and time
        v.range(
            "place.latitude_deg",
            self.place.latitude_deg,
            -90.0,
            90.0,
            "a latitude in degrees from -90 to 90",
        )?;
        v.range(
            "place.longitude_deg",
            self.place.longitude_deg,
            -180.0,
            180.0,
            "a longitude in degrees from -180 to 180",
        )?;
        // The local frame's origin (its axes degenerate at the poles).
        crate::geography::local_frame(self, file)?;
        v.finite("place.utc_offset_h", self.place.utc_offset_h)?;
        self.start_time().map_err(|e| e.in_file(file))?;
        crate::limits::check_sun_range(self, file)?;
        // aircraft
        let a = &self.aircraft;
        v.unit_interval("aircraft.motor_efficiency", a.motor_efficiency)?;
        v.unit_interval("aircraft.panel_efficiency", a.panel_efficiency)?;
        v.positive("aircraft.wing_area_m2", a.wing_area_m2, "square metres")?;
        v.non_negative("aircraft.panel_area_m2", a.panel_area_m2, "square metres")?;
        v.positive("aircraft.weight_n", a.weight_n, "newtons")?;
        v.non_negative("aircraft.static_power_w", a.static_power_w, "watts")?;
        v.range(
            "aircraft.speed_m_s",
            a.speed_m_s,
            crate::limits::MIN_SPEED_M_S,
            crate::limits::MAX_SPEED_M_S,
            &format!(
                "an airspeed from {} to {} m/s",
                crate::limits::MIN_SPEED_M_S,
                crate::limits::MAX_SPEED_M_S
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
            0.0,
            90.0,
            "a bank angle in degrees, above 0 and below 90",
        )?;
        v.count("aircraft.n_mu", a.n_mu as u64, 1, 50)?;
        v.count("aircraft.n_phi", a.n_phi as u64, 1, 50)?;
        v.open_range(
            "aircraft.theta_max_deg",
            a.theta_max_deg,
            0.0,
            90.0,
            "a flight path angle bound in degrees, above 0 and below 90",
        )?;
        // energy
        let e = &self.energy;
        v.positive("energy.e_max_wh", e.e_max_wh, "watt-hours")?;
        v.positive("energy.e0_wh", e.e0_wh, "watt-hours")?;
        if e.e0_wh > e.e_max_wh {
            return Err(ScenarioError::value(
                file,
                "energy.e0_wh",
                e.e0_wh,
                format!("at most energy.e_max_wh = {}", e.e_max_wh),
            ));
        }
        v.non_negative("energy.reserve_wh", e.reserve_wh, "watt-hours")?;
        if e.reserve_wh >= e.e0_wh {
            return Err(ScenarioError::value(
                file,
                "energy.reserve_wh",
                e.reserve_wh,
                format!("below energy.e0_wh = {}", e.e0_wh),
            ));
        }
        v.non_negative(
            "energy.irradiance_w_m2",
            e.irradiance_w_m2,
            "watts per square metre",
        )?;
        // clouds
        let c = &self.clouds;
        v.altitude("clouds.z_low_m", c.z_low_m)?;
        v.altitude("clouds.z_up_m", c.z_up_m)?;
        if c.z_up_m < c.z_low_m {
            return Err(ScenarioError::value(
                file,
                "clouds.z_up_m",
                c.z_up_m,
                format!("at least clouds.z_low_m = {}", c.z_low_m),
            ));
        }
        v.non_negative(
            "clouds.beta_c_per_m",
            c.beta_c_per_m,
            "an absorption coefficient per metre",
        )?;
        // mission
        let m = &self.mission;
        v.positive("mission.safety_distance_m", m.safety_distance_m, "metres")?;
        if m.safety_distance_m > crate::limits::MAX_SAFETY_DISTANCE_M {
            return Err(ScenarioError::value(
                file,
                "mission.safety_distance_m",
                Shown(m.safety_distance_m),
                format!(
                    "a safety distance above 0 and at most {} m",
                    crate::limits::MAX_SAFETY_DISTANCE_M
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
            crate::geography::check_geo(file, "mission.depot", g, true)?;
        } else {
            v.coordinate("mission.depot.x_m", m.depot.x_m)?;
            v.coordinate("mission.depot.y_m", m.depot.y_m)?;
            v.altitude("mission.depot.z_m", m.depot.z_m)?;
        }
        v.altitude("mission.ceiling_m", m.ceiling_m)?;
        if m.depot.z_m > m.ceiling_m {
            return Err(ScenarioError::value(
                file,
                "mission.depot.z_m",
                m.depot.z_m,
                format!("at most mission.ceiling_m = {}", m.ceiling_m),
            ));
        }
        // neighbourhood
        v.length("neighbourhood.radius_m", self.neighbourhood.radius_m)?;
        if self.neighbourhood.shape == ShapeKind::Cylinder {
            v.length("neighbourhood.height_m", self.neighbourhood.height_m)?;
        } else {
            v.finite("neighbourhood.height_m", self.neighbourhood.height_m)?;
        }
        // terrain
        match self.terrain.source {
            TerrainSource::Synthetic => {
                crate::geography::check_dem_terrain(file, &self.terrain)?;
                let s = self.terrain.synthetic.as_ref().ok_or_else(|| {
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
                crate::geography::check_dem_terrain(file, &self.terrain)?;
            }
        }
        // planner
        let p = &self.planner;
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
            if z >= m.ceiling_m {
                return Err(ScenarioError::value(
                    file,
                    "planner.sample_z_min_m",
                    Shown(z),
                    format!("below mission.ceiling_m = {}", Shown(m.ceiling_m)),
                ));
            }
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
            0.0,
            180.0,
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
        // sites
        if self.sites.is_empty() {
            return Err(ScenarioError::value(
                file,
                "sites",
                "[]",
                "at least one [[sites]] entry",
            ));
        }
        if self.sites.len() > MAX_SITES {
            return Err(ScenarioError::value(
                file,
                "sites",
                self.sites.len(),
                format!("at most {MAX_SITES} sites"),
            ));
        }
        for (i, s) in self.sites.iter().enumerate() {
            if s.name.trim().is_empty() {
                return Err(ScenarioError::value(
                    file,
                    &format!("sites[{i}].name"),
                    format!("{:?}", s.name),
                    "a non-empty name",
                ));
            }
            if let Some(j) = self.sites[..i].iter().position(|o| o.name == s.name) {
                return Err(ScenarioError::value(
                    file,
                    &format!("sites[{i}].name"),
                    format!("{:?}", s.name),
                    format!("a name not used by another site (sites[{j}] has it)"),
                ));
            }
            if let Some(g) = &s.geo {
                crate::geography::check_geo(file, &format!("sites[{i}]"), g, false)?;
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
}

/// Largest K accepted (samples per tree).
pub const MAX_SAMPLES_PER_TREE: u64 = 10_000_000;
/// Largest number of sites accepted.
pub const MAX_SITES: usize = 1000;
/// Largest synthetic grid accepted [nodes].
pub const MAX_GRID_NODES: u64 = 50_000_000;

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

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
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
    fn range(
        &self,
        field: &str,
        x: f64,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<(), ScenarioError> {
        if x.is_finite() && x >= lo && x <= hi {
            Ok(())
        } else {
            Err(ScenarioError::value(self.file, field, Shown(x), what))
        }
    }
    fn open_range(
        &self,
        field: &str,
        x: f64,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<(), ScenarioError> {
        if x.is_finite() && x > lo && x < hi {
            Ok(())
        } else {
            Err(ScenarioError::value(self.file, field, Shown(x), what))
        }
    }
    /// A horizontal coordinate of the local frame: finite, within ±[`crate::limits::MAX_COORDINATE_M`].
    fn coordinate(&self, field: &str, x: f64) -> Result<(), ScenarioError> {
        let lim = crate::limits::MAX_COORDINATE_M;
        self.range(
            field,
            x,
            -lim,
            lim,
            &format!(
                "a coordinate in metres from {} to {}",
                Shown(-lim),
                Shown(lim)
            ),
        )
    }
    /// An altitude or height: finite, within ±[`crate::limits::MAX_ALTITUDE_M`].
    fn altitude(&self, field: &str, x: f64) -> Result<(), ScenarioError> {
        let lim = crate::limits::MAX_ALTITUDE_M;
        self.range(
            field,
            x,
            -lim,
            lim,
            &format!(
                "an altitude in metres from {} to {}",
                Shown(-lim),
                Shown(lim)
            ),
        )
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
