//! The scenario file's JSON Schema (draft 2020-12), for editors that complete
//! and check TOML against one (taplo, Even Better TOML).
//!
//! The structure, the descriptions (the fields' documentation), what is
//! required and the defaults come from the types the file is read into, by
//! `schemars`; positions and the initial heading, which have their own
//! `Deserialize`, describe their accepted forms by hand. On top of that go
//! the ranges of [`Scenario::validate`] that a schema can state exactly, in
//! [`BOUNDS`]. What needs two fields at once (`e0_wh` at most `e_max_wh`, the
//! depot below the ceiling, unique site names, the fields a terrain source
//! needs) is left to the checks: a file the schema accepts can still be
//! refused, but one that `solar-uav scenario FILE` accepts is never refused by
//! the schema.

use schemars::generate::SchemaSettings;
use serde_json::{json, Map, Value};

use crate::limits::{
    MAX_ALTITUDE_M, MAX_COORDINATE_M, MAX_SAFETY_DISTANCE_M, MAX_SAMPLES_PER_TREE, MAX_SITES,
    MAX_SPEED_M_S, MIN_LENGTH_M, MIN_SPEED_M_S,
};
use crate::scenario::Scenario;

/// The schema's `title`.
const SCHEMA_TITLE: &str = "solar-uav scenario file";

/// One end of a range: none, inclusive or exclusive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum End {
    /// Unbounded.
    Open,
    /// The value itself is allowed.
    Incl(f64),
    /// Only values beyond it are allowed.
    Excl(f64),
}

use End::{Excl, Incl, Open};

const C: f64 = MAX_COORDINATE_M;
const A: f64 = MAX_ALTITUDE_M;

/// The ranges [`Scenario::validate`] enforces on one field whatever the other
/// fields hold, by the field's name in its messages (`[]` for any element of
/// an array). The `terrain.synthetic` ones hold only with
/// `terrain.source = "synthetic"` (the table is not read otherwise), so the
/// schema states them under that condition.
pub(crate) const BOUNDS: &[(&str, End, End)] = &[
    // ±89.9, not ±90: the local frame's axes degenerate at the poles.
    ("place.latitude_deg", Incl(-89.9), Incl(89.9)),
    ("place.longitude_deg", Incl(-180.0), Incl(180.0)),
    ("place.utc_offset_h", Incl(-12.0), Incl(14.0)),
    ("aircraft.motor_efficiency", Excl(0.0), Incl(1.0)),
    ("aircraft.panel_efficiency", Excl(0.0), Incl(1.0)),
    ("aircraft.wing_area_m2", Excl(0.0), Open),
    ("aircraft.panel_area_m2", Incl(0.0), Open),
    ("aircraft.weight_n", Excl(0.0), Open),
    ("aircraft.static_power_w", Incl(0.0), Open),
    (
        "aircraft.speed_m_s",
        Incl(MIN_SPEED_M_S),
        Incl(MAX_SPEED_M_S),
    ),
    ("aircraft.parasitic_drag_coefficient", Incl(0.0), Open),
    ("aircraft.aspect_ratio", Excl(0.0), Open),
    ("aircraft.oswald_efficiency", Excl(0.0), Incl(1.0)),
    ("aircraft.air_density_kg_m3", Excl(0.0), Open),
    ("aircraft.pitch_rate_max_deg_per_min", Excl(0.0), Open),
    ("aircraft.bank_max_deg", Excl(0.0), Excl(90.0)),
    ("aircraft.n_mu", Incl(1.0), Incl(50.0)),
    ("aircraft.n_phi", Incl(1.0), Incl(50.0)),
    ("aircraft.theta_max_deg", Excl(0.0), Excl(90.0)),
    ("energy.e_max_wh", Excl(0.0), Open),
    ("energy.e0_wh", Excl(0.0), Open),
    ("energy.reserve_wh", Incl(0.0), Open),
    ("energy.irradiance_w_m2", Incl(0.0), Open),
    ("clouds.z_low_m", Incl(-A), Incl(A)),
    ("clouds.z_up_m", Incl(-A), Incl(A)),
    ("clouds.beta_c_per_m", Incl(0.0), Open),
    (
        "wind.speed_m_s",
        Incl(0.0),
        Incl(crate::checks::MAX_WIND_SPEED_M_S),
    ),
    ("wind.from_deg", Incl(0.0), Incl(360.0)),
    ("wind.layers[].altitude_m", Incl(-A), Incl(A)),
    (
        "wind.layers[].speed_m_s",
        Incl(0.0),
        Incl(crate::checks::MAX_WIND_SPEED_M_S),
    ),
    ("wind.layers[].from_deg", Incl(0.0), Incl(360.0)),
    (
        "mission.safety_distance_m",
        Excl(0.0),
        Incl(MAX_SAFETY_DISTANCE_M),
    ),
    ("mission.ceiling_m", Incl(-A), Incl(A)),
    ("neighbourhood.radius_m", Incl(MIN_LENGTH_M), Incl(C)),
    ("terrain.cell_size_m", Excl(0.0), Open),
    ("terrain.region_margin_m", Incl(0.0), Incl(C)),
    ("terrain.synthetic.x_min_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.y_min_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.width_m", Excl(0.0), Open),
    ("terrain.synthetic.depth_m", Excl(0.0), Open),
    ("terrain.synthetic.cell_size_m", Excl(0.0), Open),
    ("terrain.synthetic.base_height_m", Incl(-A), Incl(A)),
    ("terrain.synthetic.noise_amplitude_m", Incl(0.0), Incl(A)),
    ("terrain.synthetic.noise_wavelength_m", Excl(0.0), Open),
    ("terrain.synthetic.peaks[].x_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.peaks[].y_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.peaks[].height_m", Incl(-A), Incl(A)),
    (
        "terrain.synthetic.peaks[].radius_m",
        Incl(MIN_LENGTH_M),
        Incl(C),
    ),
    ("terrain.synthetic.ridges[].x0_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.ridges[].y0_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.ridges[].x1_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.ridges[].y1_m", Incl(-C), Incl(C)),
    ("terrain.synthetic.ridges[].height_m", Incl(-A), Incl(A)),
    (
        "terrain.synthetic.ridges[].half_width_m",
        Incl(MIN_LENGTH_M),
        Incl(C),
    ),
    ("planner.delta_s", Excl(0.0), Incl(3600.0)),
    ("planner.k", Incl(1.0), Incl(MAX_SAMPLES_PER_TREE as f64)),
    ("planner.goal_bias", Incl(0.0), Excl(1.0)),
    ("planner.sample_z_min_m", Incl(-A), Incl(A)),
    ("planner.sample_z_max_m", Incl(-A), Incl(A)),
    ("planner.leg_sample_margin_m", Excl(0.0), Open),
    ("planner.horizon_h", Excl(0.0), Incl(48.0)),
    ("planner.energy_margin_wh", Incl(0.0), Open),
    ("planner.suitable_tolerance_m", Incl(0.0), Open),
    ("planner.connect_position_tolerance_m", Excl(0.0), Open),
    (
        "planner.connect_heading_tolerance_deg",
        Excl(0.0),
        Excl(180.0),
    ),
    ("planner.near_gamma_m", Excl(0.0), Open),
    ("planner.near_radius_max_m", Excl(0.0), Open),
    ("planner.rewire_subtree_limit", Incl(1.0), Incl(1_000_000.0)),
];

/// The prefix of the [`BOUNDS`] that hold only for a synthetic terrain.
const SYNTHETIC: &str = "terrain.synthetic.";

impl Scenario {
    /// The JSON Schema (draft 2020-12) of the scenario file, as
    /// `solar-uav scenario --schema` prints it: the file as TOML turned into
    /// JSON is valid against it whenever [`Scenario::from_toml_str_validated`]
    /// accepts the file (see the module's documentation for what only the
    /// checks refuse).
    pub fn file_schema() -> Value {
        let generator = SchemaSettings::draft2020_12().into_generator();
        let mut schema = generator.into_root_schema_for::<Scenario>().to_value();
        if let Some(root) = schema.as_object_mut() {
            root.insert("title".into(), json!(SCHEMA_TITLE));
        }
        let mut synthetic_bounds = Value::Object(Map::new());
        for (path, lo, hi) in BOUNDS {
            let constraints = range_keywords(*lo, *hi);
            match path.strip_prefix(SYNTHETIC) {
                Some(rest) => merge(conditional_target(&mut synthetic_bounds, rest), constraints),
                None => {
                    if let Some(target) = resolve(&mut schema, path) {
                        merge(target, constraints);
                    }
                }
            }
        }
        if let Some(terrain) = resolve(&mut schema, "terrain") {
            terrain["if"] = json!({
                "properties": {"source": {"const": "synthetic"}},
                "required": ["source"]
            });
            terrain["then"] = json!({
                "required": ["synthetic"],
                "properties": {"synthetic": synthetic_bounds}
            });
        }
        if let Some(margin) = resolve(&mut schema, "terrain.region_margin_m") {
            margin["default"] = json!(crate::defaults::REGION_MARGIN_M);
        }
        if let Some(region) = resolve(&mut schema, "terrain.region") {
            region["default"] = json!(crate::TerrainRegion::default().as_str());
        }
        if let Some(offset) = resolve(&mut schema, "place.utc_offset_h") {
            offset["multipleOf"] = json!(0.25);
        }
        if let Some(sites) = resolve(&mut schema, "sites") {
            sites["minItems"] = json!(1);
            sites["maxItems"] = json!(MAX_SITES);
        }
        tidy_descriptions(&mut schema);
        schema
    }
}

/// `minimum`/`exclusiveMinimum` and `maximum`/`exclusiveMaximum` for a range.
fn range_keywords(lo: End, hi: End) -> Map<String, Value> {
    let mut m = Map::new();
    for (end, inclusive, exclusive) in [
        (lo, "minimum", "exclusiveMinimum"),
        (hi, "maximum", "exclusiveMaximum"),
    ] {
        match end {
            Open => {}
            Incl(x) => {
                m.insert(inclusive.into(), json!(x));
            }
            Excl(x) => {
                m.insert(exclusive.into(), json!(x));
            }
        }
    }
    m
}

/// Puts `keywords` into the object `target`, replacing any there (such as the
/// `minimum: 0` an unsigned integer has).
fn merge(target: &mut Value, keywords: Map<String, Value>) {
    if let Some(t) = target.as_object_mut() {
        if keywords.contains_key("exclusiveMinimum") {
            t.remove("minimum");
        }
        t.extend(keywords);
    }
}

/// The subschema of the field `path` (`a.b[].c`), following `$ref`s into
/// `$defs`; `None` if the schema has no such field.
pub(crate) fn resolve<'a>(schema: &'a mut Value, path: &str) -> Option<&'a mut Value> {
    let defs = schema.get("$defs").cloned().unwrap_or(Value::Null);
    let mut location: Vec<String> = Vec::new();
    for segment in path.split('.') {
        let (name, items) = match segment.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (segment, false),
        };
        location = follow_ref(schema, &defs, location)?;
        location.extend(["properties".to_string(), name.to_string()]);
        pointer(schema, &location)?;
        if items {
            location = follow_ref(schema, &defs, location)?;
            location.push("items".to_string());
        }
    }
    let location = follow_ref(schema, &defs, location)?;
    pointer_mut(schema, &location)
}

/// `location`, or where its `$ref` (`#/$defs/Name`) points.
fn follow_ref(schema: &Value, defs: &Value, location: Vec<String>) -> Option<Vec<String>> {
    let here = pointer(schema, &location)?;
    match here.get("$ref").and_then(Value::as_str) {
        Some(r) => {
            let name = r.strip_prefix("#/$defs/")?;
            defs.get(name)?;
            Some(vec!["$defs".to_string(), name.to_string()])
        }
        None => Some(location),
    }
}

fn pointer<'a>(v: &'a Value, location: &[String]) -> Option<&'a Value> {
    location.iter().try_fold(v, |v, k| v.get(k))
}

fn pointer_mut<'a>(v: &'a mut Value, location: &[String]) -> Option<&'a mut Value> {
    location.iter().try_fold(v, |v, k| v.get_mut(k))
}

/// The place for the field `path` (`a.b[].c`) in a conditional subschema
/// built of `properties` and `items` only, made as needed.
fn conditional_target<'a>(root: &'a mut Value, path: &str) -> &'a mut Value {
    let mut v = root;
    for segment in path.split('.') {
        let (name, items) = match segment.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (segment, false),
        };
        v = &mut v["properties"][name];
        if items {
            v = &mut v["items"];
        }
    }
    if !v.is_object() {
        *v = Value::Object(Map::new());
    }
    v
}

/// Joins the lines of every description (a doc comment's line breaks are
/// not the text's) and appends "Default: X." to that of every field with a
/// scalar `default`, for editors that show the description alone.
fn tidy_descriptions(v: &mut Value) {
    match v {
        Value::Object(m) => {
            let default = m
                .get("default")
                .filter(|d| !d.is_array() && !d.is_object())
                .cloned();
            if let Some(Value::String(desc)) = m.get_mut("description") {
                *desc = desc.replace('\n', " ");
                if let Some(d) = default {
                    desc.push_str(&format!(" Default: {d}."));
                }
            }
            m.values_mut().for_each(tidy_descriptions);
        }
        Value::Array(a) => a.iter_mut().for_each(tidy_descriptions),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sets the field `path` (`a.b[].c`, `[]` the first element) of a TOML document.
    fn set(doc: &mut toml::Value, path: &str, value: toml::Value) {
        let segments: Vec<&str> = path.split('.').collect();
        let mut v = doc;
        for (i, segment) in segments.iter().enumerate() {
            let (name, items) = match segment.strip_suffix("[]") {
                Some(n) => (n, true),
                None => (*segment, false),
            };
            let table = v.as_table_mut().unwrap_or_else(|| panic!("{path}"));
            if i + 1 == segments.len() {
                table.insert(name.to_string(), value);
                return;
            }
            v = table.get_mut(name).unwrap_or_else(|| panic!("{path}"));
            if items {
                v = &mut v.as_array_mut().unwrap()[0];
            }
        }
    }

    /// Whether [`Scenario::validate`] refuses `doc` for the field `path`
    /// (rather than accepting it, or refusing another field first).
    fn refused_for(doc: &toml::Value, path: &str) -> bool {
        let text = toml::to_string(doc).unwrap();
        match Scenario::from_toml_str_validated(&text, "probe.toml") {
            Ok(_) => false,
            Err(e) => e.field == path.replace("[]", "[0]"),
        }
    }

    /// Other fields a probe of `path` needs changed first, so that a check
    /// relating two fields does not refuse the probed one.
    fn context(path: &str) -> Vec<(&'static str, toml::Value)> {
        match path {
            "clouds.z_up_m" => vec![("clouds.z_low_m", toml::Value::Float(-A))],
            "mission.depot.z_m" => vec![("mission.ceiling_m", toml::Value::Float(A))],
            // The wind's fields exist only with their model.
            "wind.speed_m_s" | "wind.from_deg" => vec![(
                "wind",
                toml::from_str("model = \"constant\"\nspeed_m_s = 1.0\nfrom_deg = 0.0").unwrap(),
            )],
            p if p.starts_with("wind.layers") => vec![(
                "wind",
                toml::from_str(
                    "model = \"layers\"\nlayers = [{ altitude_m = 1000.0, speed_m_s = 1.0, from_deg = 0.0 }]",
                )
                .unwrap(),
            )],
            // Only a resampled DEM takes a grid spacing.
            "terrain.cell_size_m" | "terrain.region_margin_m" => vec![
                ("terrain.source", toml::Value::String("geotiff".into())),
                ("terrain.path", toml::Value::String("dem.tif".into())),
            ],
            _ => vec![],
        }
    }

    /// Ends that are the single-field limit but that no file reaches, because
    /// another check relating fields is stricter there.
    fn unreachable(path: &str, upper: bool) -> bool {
        match (path, upper) {
            // Below mission.ceiling_m, itself at most MAX_ALTITUDE_M.
            ("planner.sample_z_min_m", true) => true,
            // The grid's node count bounds the spacing from below.
            ("terrain.synthetic.cell_size_m", false) => true,
            _ => false,
        }
    }

    /// Probes both ends of a range just inside and just outside: `validate`
    /// must refuse `path` outside and (unless [`unreachable`]) accept it inside.
    fn probe(paper: &toml::Value, path: &str, (lo, hi): (End, End), integer: bool) {
        let value = |x: f64| {
            if integer {
                toml::Value::Integer(x as i64)
            } else {
                toml::Value::Float(x)
            }
        };
        let step = |x: f64| {
            if integer {
                1.0
            } else {
                x.abs().max(1.0) * 1e-6
            }
        };
        let mut base = paper.clone();
        for (field, v) in context(path) {
            set(&mut base, field, v);
        }
        // (upper, inside, outside) for each end.
        let mut probes = Vec::new();
        match lo {
            Open => {}
            Incl(x) => probes.push((false, x, x - step(x))),
            Excl(x) => probes.push((false, x + step(x), x)),
        }
        match hi {
            Open => {}
            Incl(x) => probes.push((true, x, x + step(x))),
            Excl(x) => probes.push((true, x - step(x), x)),
        }
        for (upper, inside, outside) in probes {
            if integer && outside < 0.0 {
                continue; // an unsigned field: the reader refuses it
            }
            let mut doc = base.clone();
            set(&mut doc, path, value(outside));
            assert!(refused_for(&doc, path), "{path} = {outside} is accepted");
            if !unreachable(path, upper) {
                set(&mut doc, path, value(inside));
                assert!(!refused_for(&doc, path), "{path} = {inside} is refused");
            }
        }
    }

    /// The range a subschema states.
    fn range_of(s: &Value) -> (End, End) {
        let end = |incl: &str, excl: &str| match (s[incl].as_f64(), s[excl].as_f64()) {
            (Some(x), None) => Incl(x),
            (None, Some(x)) => Excl(x),
            (None, None) => Open,
            _ => panic!("{s}"),
        };
        (
            end("minimum", "exclusiveMinimum"),
            end("maximum", "exclusiveMaximum"),
        )
    }

    fn paper_toml() -> toml::Value {
        toml::from_str(&Scenario::paper().to_plain_toml_string()).unwrap()
    }

    #[test]
    fn every_bound_is_where_validate_refuses() {
        let mut schema = Scenario::file_schema();
        let paper = paper_toml();
        for (path, lo, hi) in BOUNDS {
            let integer = resolve(&mut schema, path).unwrap()["type"] == "integer";
            probe(&paper, path, (*lo, *hi), integer);
        }
    }

    #[test]
    fn the_hand_written_ranges_are_where_validate_refuses() {
        let schema = Scenario::file_schema();
        let paper = paper_toml();
        for (path, pointer) in [
            ("mission.initial_psi_deg", "/$defs/InitialHeading/anyOf/1"),
            ("mission.depot.x_m", "/$defs/Point/oneOf/0/properties/x_m"),
            ("mission.depot.y_m", "/$defs/Point/oneOf/0/properties/y_m"),
            ("mission.depot.z_m", "/$defs/Point/oneOf/0/properties/z_m"),
            ("sites[].x_m", "/$defs/Site/oneOf/0/properties/x_m"),
            ("sites[].y_m", "/$defs/Site/oneOf/0/properties/y_m"),
            ("sites[].z_m", "/$defs/Site/oneOf/0/properties/z_m"),
        ] {
            let range = range_of(
                schema
                    .pointer(pointer)
                    .unwrap_or_else(|| panic!("{pointer}")),
            );
            assert!(range.0 != Open && range.1 != Open, "{path}");
            probe(&paper, path, range, false);
        }
    }

    #[test]
    fn every_bound_names_a_number_field_of_the_schema() {
        let mut schema = Scenario::file_schema();
        for (path, _, _) in BOUNDS {
            let field = resolve(&mut schema, path).unwrap_or_else(|| panic!("{path}"));
            let t = field["type"].as_str().unwrap_or("");
            assert!(t == "number" || t == "integer", "{path}: {field}");
        }
    }

    #[test]
    fn schema_has_the_sections_the_required_fields_and_the_defaults() {
        let s = Scenario::file_schema();
        assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
        assert_eq!(s["title"], SCHEMA_TITLE);
        assert_eq!(s["additionalProperties"], false);
        for section in [
            "place",
            "time",
            "aircraft",
            "energy",
            "clouds",
            "mission",
            "neighbourhood",
            "terrain",
            "planner",
            "sites",
        ] {
            assert!(s["properties"][section].is_object(), "{section}");
            assert!(
                s["required"].as_array().unwrap().contains(&json!(section)),
                "{section}"
            );
        }
        let mut s = s;
        let planner = resolve(&mut s, "planner").unwrap().clone();
        let required = planner["required"].as_array().unwrap();
        assert!(required.contains(&json!("k")));
        assert!(!required.contains(&json!("horizon_h")));
        assert_eq!(
            planner["properties"]["horizon_h"]["default"],
            json!(crate::defaults::HORIZON_H)
        );
        assert!(planner["properties"]["horizon_h"]["description"]
            .as_str()
            .unwrap()
            .ends_with(" Default: 10.0."));
        let reserve = resolve(&mut s, "energy.reserve_wh").unwrap();
        assert_eq!(reserve["default"], json!(0.0));
        // No field admits null: TOML has none.
        let text = s.to_string();
        assert!(!text.contains("null"), "{text}");
        // Only keywords draft 7 has too, for editors whose validators predate 2020-12.
        for newer in [
            "unevaluated",
            "prefixItems",
            "dependentRequired",
            "dependentSchemas",
            "$dynamicRef",
            "$anchor",
        ] {
            assert!(!text.contains(newer), "{newer}");
        }
    }
}
