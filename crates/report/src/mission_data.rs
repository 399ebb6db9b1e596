//! What the mission figures and the report page show: the terrain, the
//! sites and the tours, independent of how they are drawn.

use solar_uav_plan::Method;
use solar_uav_world::height_field::HeightField;

/// One trajectory for the plots: samples at every second (or decimated).
#[derive(Debug, Clone)]
pub struct Trace {
    /// The method that planned it.
    pub method: Method,
    /// Time since the start [h].
    pub t_h: Vec<f64>,
    /// East [m].
    pub x_m: Vec<f64>,
    /// North [m].
    pub y_m: Vec<f64>,
    /// Altitude [m].
    pub z_m: Vec<f64>,
    /// Terrain height under the UAV [m] (NaN outside the terrain).
    pub ground_m: Vec<f64>,
    /// Residual energy [Wh].
    pub energy_wh: Vec<f64>,
    /// Consumption power P_m + P_0 [W].
    pub consumed_w: Vec<f64>,
    /// Harvesting power [W] (0 in the shadow).
    pub solar_w: Vec<f64>,
    /// Entry time into each neighbourhood in visiting order, the depot's last [h].
    pub visits_h: Vec<f64>,
}

/// What the mission figures show.
pub struct MissionData<'a> {
    /// The terrain.
    pub terrain: &'a HeightField,
    /// Whether the terrain surface at (x, y) [m] is lit at the start.
    pub surface_lit_at_start: &'a (dyn Fn(f64, f64) -> bool + Sync),
    /// Local start time, for labels (`2021-01-01 13:00`).
    pub start_label: String,
    /// Cloud layer (Z_low, Z_up) [m], if clouds are on.
    pub clouds_m: Option<(f64, f64)>,
    /// Depot [m].
    pub depot_m: [f64; 3],
    /// Where a tour re-planned from the air starts [m]; `None` when the tours
    /// start at the depot.
    pub start_in_air_m: Option<[f64; 3]>,
    /// Sites in visiting order: name and position [m].
    pub sites: Vec<(String, [f64; 3])>,
    /// Horizontal radius of the neighbourhoods [m].
    pub neighbourhood_radius_m: f64,
    /// Battery capacity E_max [Wh].
    pub e_max_wh: f64,
    /// The energy the tour must stay above: 0, or the reserve R [Wh].
    pub energy_floor_wh: f64,
    /// The local frame of a place on Earth (a real-terrain scenario), for
    /// latitude and longitude on the map; `None` for the synthetic range.
    pub frame: Option<solar_uav_world::geodesy::LocalFrame>,
    /// The ceiling [m] (infinite without one).
    pub ceiling_m: f64,
    /// The height band of a neighbourhood around its site [m]: below and above
    /// the site's altitude (a cylinder: 0 and its height; a sphere: ± its radius).
    pub neighbourhood_band_m: (f64, f64),
    /// The tours (feasible ones only).
    pub traces: Vec<Trace>,
    /// The wind the map draws as arrows; none in still air.
    pub wind_arrows: WindArrows,
    /// The flight space's rectangle (x min, x max, y min, y max) [m] where
    /// it is smaller than the terrain drawn (a DEM planned in the mission's
    /// region); `None` when the whole terrain is flown.
    pub flight_region_m: Option<(f64, f64, f64, f64)>,
}

/// The wind on a grid over the map at one altitude, at the start.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WindArrows {
    /// The altitude the wind is taken at [m].
    pub altitude_m: f64,
    /// Each grid position `(x, y)` [m] with the wind's east and north
    /// components there [m/s]; empty in still air.
    pub arrows: Vec<([f64; 2], [f64; 2])>,
}
