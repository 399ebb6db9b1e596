//! `report.html`: one self-contained page (no network, no other file) with
//! the run's Table 3, the validation verdict of each tour, an interactive 3D
//! view of the terrain and the trajectories (plotly.js, gl3d bundle, inlined),
//! the plots (PNG, inlined as data URIs) and the scenario.
//!
//! For tests and tools, the page marks itself on its `<html>` element:
//! `data-js-errors` collects every JavaScript error, `data-view3d="drawn"`
//! once the 3D view is drawn, and `data-view3d-rect="x,y,w,h"` (CSS pixels,
//! page coordinates) says where it is. Table 3's cells carry `data-alg` and
//! `data-key` (the keys of `summary.json`'s `algorithms.<name>`).

use std::fmt::Write as _;

use sha2::Digest as _;

use solar_uav_plan::Method;

use solar_uav_io::table3::{table3_cell, table3_lower_bound_h, table3_methods, TABLE3_ROWS};

use crate::encode::base64;
use crate::mission_data::MissionData;

/// plotly.js, gl3d partial bundle, minified: npm package
/// `plotly.js-gl3d-dist-min` 4.1.1, MIT licence (`vendor/plotly/LICENSE`).
pub static PLOTLY_GL3D: &str = include_str!("../vendor/plotly/plotly-gl3d.min.js");

/// Version of the inlined plotly.js bundle.
pub const PLOTLY_VERSION: &str = "4.1.1";

/// The verdict of one tour.
pub struct TourVerdict {
    /// The method that planned it.
    pub method: Method,
    /// `Some(true)` accepted by the independent validator, `Some(false)` rejected, `None` no tour.
    pub verdict: Option<bool>,
}

/// What the page shows.
pub struct ReportPage<'a> {
    /// The scenario as TOML.
    pub scenario_toml: String,
    /// `summary.json`.
    pub summary: &'a serde_json::Value,
    /// Verdicts, in the order of [`Method::ALL`].
    pub verdicts: &'a [TourVerdict],
    /// Terrain, sites and trajectories (for the 3D view).
    pub data: &'a MissionData<'a>,
    /// Figures: caption and PNG bytes.
    pub images: Vec<(&'a str, Vec<u8>)>,
}

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `text` as a JavaScript string literal that is safe inside a `<script>`
/// element: JSON-escaped (quotes, backslashes, control characters), with
/// `<`, `>`, `&` and the line separators U+2028 and U+2029 as `\uXXXX`
/// escapes, so that no input text can end the script (`</script>`) or open
/// markup, whatever a scenario names its sites.
pub fn script_string(text: &str) -> String {
    serde_json::to_string(text)
        .expect("a string serialises to JSON")
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
        .replace('\u{2028}', "\\u2028")
        .replace('\u{2029}', "\\u2029")
}

fn json_numbers(v: impl Iterator<Item = f64>, decimals: usize) -> String {
    let mut s = String::from("[");
    for (i, x) in v.enumerate() {
        if i > 0 {
            s.push(',');
        }
        if x.is_finite() {
            let _ = write!(s, "{x:.decimals$}");
        } else {
            s.push_str("null");
        }
    }
    s.push(']');
    s
}

/// Largest side of the terrain grid in the 3D view [nodes].
pub const VIEW3D_GRID: usize = 160;
/// Trajectory sample step in the 3D view [samples, i.e. s].
pub const VIEW3D_STEP: usize = 10;

/// The 3D view's name for where a re-planned tour starts, as the map's legend says it.
const START_IN_AIR_LABEL: &str = "start in the air (re-plan)";

/// The plotly traces and layout of the 3D view, as a JavaScript object literal.
fn view3d_json(d: &MissionData) -> String {
    let t = d.terrain;
    let step = t.ncols().max(t.nrows()).div_ceil(VIEW3D_GRID).max(1);
    let cols: Vec<usize> = (0..t.ncols()).step_by(step).collect();
    let rows: Vec<usize> = (0..t.nrows()).step_by(step).collect();
    let xs = json_numbers(cols.iter().map(|&c| t.node_x_m(c) / 1000.0), 3);
    let ys = json_numbers(rows.iter().map(|&r| t.node_y_m(r) / 1000.0), 3);
    let mut zs = String::from("[");
    for (k, &r) in rows.iter().enumerate() {
        if k > 0 {
            zs.push(',');
        }
        zs.push_str(&json_numbers(
            cols.iter().map(|&c| t.node_height_m(c, r)),
            0,
        ));
    }
    zs.push(']');
    let mut traces = format!(
        "{{type:'surface',name:'terrain',x:{xs},y:{ys},z:{zs},colorscale:[[0,'rgb(70,130,70)'],[0.3,'rgb(165,175,95)'],[0.6,'rgb(160,120,80)'],[0.85,'rgb(200,190,180)'],[1,'rgb(255,255,255)']],showscale:true,colorbar:{{title:{{text:'height [m]'}},len:0.6}},hovertemplate:'x %{{x:.2f}} km<br>y %{{y:.2f}} km<br>%{{z:.0f}} m<extra>terrain</extra>'}}"
    );
    // Algorithm 3 widest and first, as on the map, so that coinciding tours stay visible.
    let mut order: Vec<&crate::mission_data::Trace> = d.traces.iter().collect();
    order.sort_by_key(|t| std::cmp::Reverse(t.method.line_width_px()));
    for tr in order {
        let idx: Vec<usize> = (0..tr.t_h.len())
            .step_by(VIEW3D_STEP)
            .chain(tr.t_h.len().checked_sub(1))
            .collect();
        let c = tr.method.rgb();
        let _ = write!(
            traces,
            ",{{type:'scatter3d',mode:'lines',name:'{}',x:{},y:{},z:{},line:{{color:'rgb({},{},{})',width:{}}},hovertemplate:'%{{z:.0f}} m<extra>{}</extra>'}}",
            tr.method.label(),
            json_numbers(idx.iter().map(|&i| tr.x_m[i] / 1000.0), 3),
            json_numbers(idx.iter().map(|&i| tr.y_m[i] / 1000.0), 3),
            json_numbers(idx.iter().map(|&i| tr.z_m[i]), 1),
            c[0],
            c[1],
            c[2],
            tr.method.line_width_px() + 2,
            tr.method.name()
        );
    }
    let names: Vec<String> = d
        .sites
        .iter()
        .enumerate()
        .map(|(i, (n, _))| script_string(&format!("{} {n}", i + 1)))
        .collect();
    let _ = write!(
        traces,
        ",{{type:'scatter3d',mode:'markers+text',name:'sites',x:{},y:{},z:{},text:[{}],marker:{{size:5,color:'black'}},textposition:'top center'}}",
        json_numbers(d.sites.iter().map(|s| s.1[0] / 1000.0), 3),
        json_numbers(d.sites.iter().map(|s| s.1[1] / 1000.0), 3),
        json_numbers(d.sites.iter().map(|s| s.1[2]), 1),
        names.join(",")
    );
    // As on the map: a re-planned tour starts where the UAV is and ends at the depot.
    let depot_label = match d.start_in_air_m {
        None => "depot",
        Some(_) => "depot (end)",
    };
    let _ = write!(
        traces,
        ",{{type:'scatter3d',mode:'markers+text',name:'{depot_label}',x:[{:.3}],y:[{:.3}],z:[{:.1}],text:['{depot_label}'],marker:{{size:6,color:'black',symbol:'diamond'}},textposition:'top center'}}",
        d.depot_m[0] / 1000.0,
        d.depot_m[1] / 1000.0,
        d.depot_m[2]
    );
    if let Some(s) = d.start_in_air_m {
        let _ = write!(
            traces,
            ",{{type:'scatter3d',mode:'markers+text',name:'{START_IN_AIR_LABEL}',x:[{:.3}],y:[{:.3}],z:[{:.1}],text:['start'],marker:{{size:6,color:'black',symbol:'cross'}},textposition:'top center'}}",
            s[0] / 1000.0,
            s[1] / 1000.0,
            s[2]
        );
    }
    let (x0, x1, y0, y1) = t.extent_m();
    let aspect_x = (x1 - x0) / (y1 - y0).max(1.0);
    format!(
        "{{traces:[{traces}],layout:{{margin:{{l:0,r:0,t:30,b:0}},paper_bgcolor:'white',legend:{{x:0,y:1}},scene:{{aspectmode:'manual',aspectratio:{{x:{aspect_x:.3},y:1,z:0.3}},xaxis:{{title:{{text:'x [km east]'}}}},yaxis:{{title:{{text:'y [km north]'}}}},zaxis:{{title:{{text:'altitude [m]'}}}},camera:{{eye:{{x:-0.8,y:-1.4,z:1.4}}}}}}}}}}"
    )
}

const STYLE: &str = "body{font-family:'DejaVu Sans',Arial,sans-serif;margin:20px auto;max-width:1200px;color:#222}\
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;padding:4px 10px}td{text-align:right}\
th{background:#f2f2f2}td.label{text-align:left}#view3d{width:1150px;height:700px;border:1px solid #ccc}\
img{max-width:100%;border:1px solid #ddd}pre{background:#f7f7f7;padding:10px;overflow:auto;font-size:12px}\
.ok{color:#176b17;font-weight:bold}.bad{color:#b00;font-weight:bold}.none{color:#777}";

/// The weather the tours were planned and checked in, in one sentence, when
/// `summary.json` has a `weather` object (a wind, or clouds from a forecast);
/// `None` otherwise (still air under the scenario's layer, as the paper).
pub fn weather_sentence(s: &serde_json::Value) -> Option<String> {
    solar_uav_io::weather::Weather::of_summary(s).map(|w| w.sentence())
}

/// The whole page.
pub fn report_html(p: &ReportPage) -> String {
    let s = p.summary;
    let mut h = String::with_capacity(PLOTLY_GL3D.len() + 2_000_000);
    // The page's three scripts, whose hashes the content security policy lists.
    let view_script = format!(
        "\n(function(){{\ntry{{\nvar v={};\nvar el=document.getElementById('view3d');\nPlotly.newPlot(el,v.traces,v.layout,{{displaylogo:false,responsive:false}}).then(function(){{\nvar r=el.getBoundingClientRect();\nvar d=document.documentElement;\nd.setAttribute('data-view3d-rect',[r.left+window.scrollX,r.top+window.scrollY,r.width,r.height].map(Math.round).join(','));\nd.setAttribute('data-view3d-canvas',el.querySelector('canvas')?'yes':'no');\nd.setAttribute('data-view3d','drawn');\n}}).catch(function(e){{__reportError(e);}});\n}}catch(e){{__reportError(e);}}\n}})();\n",
        view3d_json(p.data)
    );
    let scripts = [ERROR_CAPTURE_SCRIPT, PLOTLY_GL3D, view_script.as_str()];
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    let _ = writeln!(
        h,
        "<meta http-equiv=\"Content-Security-Policy\" content=\"{}\">",
        content_security_policy(&scripts)
    );
    h.push_str("<title>solar-uav mission report</title>\n");
    let _ = writeln!(h, "<style>{STYLE}</style>");
    // Error capture first, so that an error anywhere later is recorded.
    let _ = write!(
        h,
        "<script>{ERROR_CAPTURE_SCRIPT}</script>\n</head>\n<body>\n"
    );
    let start = s["initial_state"]["start_time"].as_str().unwrap_or("");
    let _ = write!(
        h,
        "<h1>Mission report</h1>\n<p>Start {}; {} sites; seed {}, K = {}. Generated by <code>solar-uav plan</code>.</p>\n",
        escape(start),
        p.data.sites.len(),
        s["scenario"]["planner"]["seed"],
        s["scenario"]["planner"]["k"]
    );
    if let Some(weather) = weather_sentence(s) {
        let _ = writeln!(h, "<p id=\"weather\">{}</p>", escape(&weather));
    }
    h.push_str("<h2>Table 3</h2>\n<table id=\"table3\">\n<tr><th></th>");
    let methods = table3_methods(s);
    for m in &methods {
        let _ = write!(h, "<th>{}</th>", escape(m.label()));
    }
    h.push_str("</tr>\n");
    for (label, key, scale, dec) in TABLE3_ROWS {
        let _ = write!(h, "<tr><td class=\"label\">{}</td>", escape(label));
        for &m in &methods {
            let _ = write!(
                h,
                "<td data-alg=\"{m}\" data-key=\"{key}\">{}</td>",
                table3_cell(s, m, key, scale, dec)
            );
        }
        h.push_str("</tr>\n");
    }
    let lb = methods
        .first()
        .map_or(f64::NAN, |&m| table3_lower_bound_h(s, m));
    let _ = write!(
        h,
        "<tr><td class=\"label\">Lower bound [h] (proven, this visiting order)</td><td colspan=\"{}\" data-key=\"lower_bound_h\">{lb:.2}</td></tr>\n</table>\n",
        methods.len()
    );
    h.push_str("<h2>Validation</h2>\n<p>Each tour is re-simulated independently (RK4, the sun at every step, ray-marched shadow, brute-force clearance) and checked against (10a)–(10e) before it is reported.</p>\n<ul id=\"verdicts\">\n");
    for v in p.verdicts {
        let not_checked = s["algorithms"][v.method.name()]["not_checked"].is_string();
        let (class, text) = match v.verdict {
            Some(true) => ("ok", "valid: passes the independent check"),
            Some(false) => ("bad", "rejected by the independent check (not reported)"),
            None if not_checked => (
                "none",
                "found, but not checked within --time-limit (not reported)",
            ),
            None => ("none", "no tour found"),
        };
        let _ = writeln!(
            h,
            "<li data-alg=\"{}\">{}: <span class=\"{class}\">{text}</span></li>",
            v.method,
            escape(v.method.label())
        );
    }
    h.push_str("</ul>\n<h2>3D view</h2>\n<p>Drag to rotate, scroll to zoom; click a legend entry to hide it. Heights are exaggerated.</p>\n<div id=\"view3d\"></div>\n");
    for (caption, png) in &p.images {
        let _ = write!(
            h,
            "<h2>{}</h2>\n<img alt=\"{}\" src=\"data:image/png;base64,{}\">\n",
            escape(caption),
            escape(caption),
            base64(png)
        );
    }
    let _ = write!(
        h,
        "<h2>Scenario</h2>\n<pre id=\"scenario\">{}</pre>\n",
        escape(&p.scenario_toml)
    );
    let program = &s["program"];
    let _ = write!(
        h,
        "<h2>Program</h2>\n<p>Written by solar-uav <span id=\"program-version\">{}</span> called as</p>\n<pre id=\"program-command-line\">{}</pre>\n",
        escape(program["version"].as_str().unwrap_or("(unknown)")),
        escape(program["command_line"].as_str().unwrap_or("(unknown)"))
    );
    let _ = writeln!(
        h,
        "<p>3D view: plotly.js {PLOTLY_VERSION} (gl3d bundle, MIT licence), inlined.</p>"
    );
    h.push_str("<script>");
    h.push_str(PLOTLY_GL3D);
    h.push_str("</script>\n<script>");
    h.push_str(&view_script);
    h.push_str("</script>\n</body>\n</html>\n");
    h
}

/// The first script of the page: it records every JavaScript error in the
/// `data-js-errors` attribute of the document (read by the browser test).
const ERROR_CAPTURE_SCRIPT: &str = "window.__reportErrors=[];function __reportError(m){window.__reportErrors.push(String(m));document.documentElement.setAttribute('data-js-errors',window.__reportErrors.join(' | '));}\nwindow.addEventListener('error',function(e){__reportError(e.message||e);});window.addEventListener('unhandledrejection',function(e){__reportError(e.reason);});";

/// The page's content security policy: nothing is loaded from anywhere
/// (`default-src 'none'`), only the page's own scripts run (each listed by
/// the SHA-256 of its text, so that a script a scenario's text smuggled in
/// would not), images only from the page itself (`data:`), no form target
/// or base URL (a policy in a meta element cannot forbid framing). plotly.js
/// needs inline styles (it adds style elements as it draws); it draws the 3D
/// view without `eval` (checked in Chromium by the browser test).
pub fn content_security_policy(scripts: &[&str]) -> String {
    let hashes: Vec<String> = scripts
        .iter()
        .map(|s| format!("'sha256-{}'", base64(&sha2::Sha256::digest(s.as_bytes()))))
        .collect();
    format!(
        "default-src 'none'; script-src {}; style-src 'unsafe-inline'; img-src data:; font-src data:; connect-src 'none'; base-uri 'none'; form-action 'none'",
        hashes.join(" ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small mission over flat ground with no tour, starting at `start_in_air_m`.
    fn view_of(start_in_air_m: Option<[f64; 3]>) -> String {
        let terrain =
            solar_uav_world::HeightField::from_fn(0.0, 0.0, 100.0, 11, 11, |_, _| 500.0).unwrap();
        let lit = |_: f64, _: f64| true;
        let data = MissionData {
            terrain: &terrain,
            surface_lit_at_start: &lit,
            start_label: "2021-01-01 13:00".into(),
            clouds_m: None,
            depot_m: [200.0, 300.0, 600.0],
            start_in_air_m,
            sites: vec![("north".into(), [500.0, 800.0, 700.0])],
            neighbourhood_radius_m: 100.0,
            e_max_wh: 100.0,
            energy_floor_wh: 0.0,
            frame: None,
            ceiling_m: f64::INFINITY,
            neighbourhood_band_m: (0.0, 100.0),
            traces: Vec::new(),
            wind_arrows: crate::mission_data::WindArrows {
                altitude_m: 600.0,
                arrows: Vec::new(),
            },
            flight_region_m: None,
        };
        view3d_json(&data)
    }

    /// A re-planned tour's 3D view marks where it starts (km east, km north,
    /// m) and calls the depot its end, as the map does; a tour from the
    /// depot has no such marker.
    #[test]
    fn the_3d_view_marks_a_start_in_the_air() {
        let replanned = view_of(Some([1234.5, 6789.0, 7450.25]));
        assert!(
            replanned.contains(
                "name:'start in the air (re-plan)',x:[1.234],y:[6.789],z:[7450.2],text:['start'],marker:{size:6,color:'black',symbol:'cross'}"
            ),
            "{replanned}"
        );
        assert!(replanned.contains("name:'depot (end)',x:[0.200],y:[0.300],z:[600.0]"));
        let from_depot = view_of(None);
        assert!(!from_depot.contains("start in the air"), "{from_depot}");
        assert!(from_depot.contains("name:'depot',x:[0.200],y:[0.300],z:[600.0]"));
    }

    #[test]
    fn base64_matches_rfc4648_examples() {
        // RFC 4648, section 10.
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }

    #[test]
    fn hostile_site_names_stay_strings_inside_the_script() {
        let hostile =
            "<img src=x onerror=alert(1)></script><script>document.title=4242</script>\u{2028}'\"&";
        let js = script_string(hostile);
        for bad in ["<", ">", "&", "\u{2028}"] {
            assert!(!js.contains(bad), "{bad:?} in {js}");
        }
        // The literal reads back as the same text.
        let back: String = serde_json::from_str(&js).unwrap();
        assert_eq!(back, hostile);
    }

    #[test]
    fn the_bundle_cannot_end_its_script_element_early() {
        assert!(!PLOTLY_GL3D.contains("</script"));
        assert!(PLOTLY_GL3D.contains(PLOTLY_VERSION));
    }

    #[test]
    fn the_policy_lists_each_script_by_its_sha256_and_allows_no_other_inline_script() {
        // SHA-256 of the empty string, base64: the FIPS 180-4 / RFC 6234 empty-message digest
        // e3b0c442…7852b855 in hex.
        let csp = content_security_policy(&["", "alert(1)"]);
        assert!(
            csp.contains("'sha256-47DEQpj8HBSa+/TImW+5JCeuQeRkm5NMpJWZG3hSuFU='"),
            "{csp}"
        );
        let script_src = csp
            .split(';')
            .find(|d| d.trim().starts_with("script-src"))
            .unwrap();
        assert!(!script_src.contains("unsafe-inline"), "{script_src}");
        assert_eq!(script_src.matches("'sha256-").count(), 2);
        assert!(csp.starts_with("default-src 'none'"));
    }
}

#[cfg(test)]
mod weather_tests {
    use super::weather_sentence;
    use serde_json::json;

    #[test]
    fn the_weather_sentence_names_the_wind_and_the_clouds_and_is_absent_in_still_air() {
        let still =
            json!({"scenario": {"clouds": {"enabled": true, "z_low_m": 3500.0, "z_up_m": 8000.0}}});
        assert_eq!(weather_sentence(&still), None);
        let windy = json!({
            "weather": {"wind": {"max_speed_m_s": 8.0}},
            "scenario": {
                "wind": {"model": "constant", "speed_m_s": 8.0, "from_deg": 270.0},
                "clouds": {"enabled": true, "z_low_m": 3500.0, "z_up_m": 8000.0},
            },
        });
        let s = weather_sentence(&windy).unwrap();
        assert!(
            s.starts_with(
                "Weather: a constant wind of 8.0 m/s from 270°; a cloud layer from 3500 to 8000 m."
            ),
            "{s}"
        );
        let forecast = json!({
            "weather": {"wind": {"max_speed_m_s": 6.3}},
            "scenario": {
                "wind": {"model": "grib2", "paths": ["/data/gfs.f003"]},
                "clouds": {"enabled": true, "source": "grib2", "paths": ["/data/clouds.grib2"]},
            },
        });
        let s = weather_sentence(&forecast).unwrap();
        assert!(s.contains("the wind of the forecast gfs.f003 (up to 6.3 m/s); the clouds of the forecast clouds.grib2"), "{s}");
    }
}
