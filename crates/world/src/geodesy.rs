//! WGS 84 coordinates: geodetic ↔ Earth-centred (ECEF) ↔ local east-north-up
//! (ENU), the planner's local frame, and UTM.
//!
//! **The planner's local frame** ([`LocalFrame`]) is the tangent plane at an
//! origin `(φ₀, λ₀)` on the WGS 84 ellipsoid: a point of latitude φ and
//! longitude λ has `x` = east and `y` = north, the ENU coordinates of the
//! ellipsoid point `(φ, λ, h = 0)` in the tangent frame at the origin (an
//! orthographic projection of the ellipsoid onto its tangent plane). Altitudes
//! are not projected: `z` is the altitude above mean sea level, as DEMs and
//! autopilots give it. So the horizontal mapping is exact both ways (the
//! inverse intersects the vertical line through the plane point with the
//! ellipsoid, a quadratic), level flight at constant `z` is level flight over
//! the curved Earth, and the only approximation of the frame is the one of any
//! map projection: horizontal lengths on the plane are shorter than on the
//! ellipsoid by about `d³/(6R²)` at distance `d` from the origin in the radial
//! direction (0.03 m at 20 km, 4.1 m at 100 km), none in the transverse one.
//!
//! UTM uses the Krüger series of the transverse Mercator projection to third
//! order in n (sub-millimetre within a zone), as in the NGA's and most
//! references' formulas.
//!
//! Tested against PROJ (pyproj) reference points in `tests` below.

/// WGS 84 semi-major axis a [m].
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS 84 flattening f.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// First eccentricity squared e² = f (2 − f).
fn e2() -> f64 {
    WGS84_F * (2.0 - WGS84_F)
}

/// Semi-minor axis b = a (1 − f) [m].
fn b_m() -> f64 {
    WGS84_A_M * (1.0 - WGS84_F)
}

/// Earth-centred, Earth-fixed coordinates [m] of a geodetic point (latitude
/// and longitude [deg], height above the ellipsoid [m]).
pub fn geodetic_to_ecef(lat_deg: f64, lon_deg: f64, h_m: f64) -> [f64; 3] {
    let (sp, cp) = lat_deg.to_radians().sin_cos();
    let (sl, cl) = lon_deg.to_radians().sin_cos();
    let n = WGS84_A_M / (1.0 - e2() * sp * sp).sqrt();
    [
        (n + h_m) * cp * cl,
        (n + h_m) * cp * sl,
        (n * (1.0 - e2()) + h_m) * sp,
    ]
}

/// Geodetic latitude, longitude [deg] and height above the ellipsoid [m] of
/// an ECEF point (Bowring's initial value and Newton-like iteration on the
/// latitude, stopped once a step moves it by less than 1e-14 rad; converged to
/// well under a micrometre near the surface).
pub fn ecef_to_geodetic(p: [f64; 3]) -> (f64, f64, f64) {
    let [x, y, z] = p;
    let lon = y.atan2(x);
    let r = x.hypot(y);
    let e2 = e2();
    let b = b_m();
    let ep2 = (WGS84_A_M * WGS84_A_M - b * b) / (b * b);
    // Bowring's parametric-latitude start.
    let beta = (WGS84_A_M * z).atan2(b * r);
    let (sb, cb) = beta.sin_cos();
    let mut lat = (z + ep2 * b * sb * sb * sb).atan2(r - e2 * WGS84_A_M * cb * cb * cb);
    // Refine until a step moves the latitude by less than 1e-14 rad (60 nm);
    // from Bowring's start near the surface that is one step, at most four.
    for _ in 0..4 {
        let sp = lat.sin();
        let n = WGS84_A_M / (1.0 - e2 * sp * sp).sqrt();
        let next = (z + e2 * n * sp).atan2(r);
        let moved = (next - lat).abs();
        lat = next;
        if moved < 1e-14 {
            break;
        }
    }
    let (sp, cp) = lat.sin_cos();
    let n = WGS84_A_M / (1.0 - e2 * sp * sp).sqrt();
    let h = if cp.abs() > 1e-3 {
        r / cp - n
    } else {
        z / sp - n * (1.0 - e2)
    };
    (lat.to_degrees(), lon.to_degrees(), h)
}

/// The local tangent-plane frame of the planner (see the module docs): east,
/// north, and altitude above mean sea level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    lat0_deg: f64,
    lon0_deg: f64,
    origin_ecef: [f64; 3],
    east: [f64; 3],
    north: [f64; 3],
    up: [f64; 3],
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl LocalFrame {
    /// The frame whose origin is the ellipsoid point at `(lat0_deg, lon0_deg)`.
    /// `None` unless the latitude is within ±89.9° (the ENU axes degenerate at
    /// the poles) and the longitude within ±180°.
    pub fn new(lat0_deg: f64, lon0_deg: f64) -> Option<LocalFrame> {
        let valid = lat0_deg.is_finite()
            && lat0_deg.abs() <= 89.9
            && lon0_deg.is_finite()
            && lon0_deg.abs() <= 180.0;
        if !valid {
            return None;
        }
        let (sp, cp) = lat0_deg.to_radians().sin_cos();
        let (sl, cl) = lon0_deg.to_radians().sin_cos();
        Some(LocalFrame {
            lat0_deg,
            lon0_deg,
            origin_ecef: geodetic_to_ecef(lat0_deg, lon0_deg, 0.0),
            east: [-sl, cl, 0.0],
            north: [-sp * cl, -sp * sl, cp],
            up: [cp * cl, cp * sl, sp],
        })
    }

    /// Latitude of the origin [deg].
    pub fn origin_lat_deg(&self) -> f64 {
        self.lat0_deg
    }

    /// Longitude of the origin [deg].
    pub fn origin_lon_deg(&self) -> f64 {
        self.lon0_deg
    }

    /// Full ENU coordinates [m] of a geodetic point (height above the
    /// ellipsoid [m]) in the tangent frame at the origin.
    pub fn geodetic_to_enu(&self, lat_deg: f64, lon_deg: f64, h_m: f64) -> [f64; 3] {
        let p = geodetic_to_ecef(lat_deg, lon_deg, h_m);
        let d = [
            p[0] - self.origin_ecef[0],
            p[1] - self.origin_ecef[1],
            p[2] - self.origin_ecef[2],
        ];
        [dot(d, self.east), dot(d, self.north), dot(d, self.up)]
    }

    /// Geodetic latitude, longitude [deg] and ellipsoidal height [m] of an ENU point.
    pub fn enu_to_geodetic(&self, enu: [f64; 3]) -> (f64, f64, f64) {
        ecef_to_geodetic(self.enu_to_ecef(enu))
    }

    fn enu_to_ecef(&self, [e, n, u]: [f64; 3]) -> [f64; 3] {
        let o = self.origin_ecef;
        [
            o[0] + e * self.east[0] + n * self.north[0] + u * self.up[0],
            o[1] + e * self.east[1] + n * self.north[1] + u * self.up[1],
            o[2] + e * self.east[2] + n * self.north[2] + u * self.up[2],
        ]
    }

    /// The planner's `(x, y)` [m] of a latitude and longitude [deg]: the east
    /// and north coordinates of the ellipsoid point there.
    pub fn to_local_xy(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let [e, n, _] = self.geodetic_to_enu(lat_deg, lon_deg, 0.0);
        (e, n)
    }

    /// The images in this frame's `(x, y)` plane of the unit vectors toward
    /// geodetic north and east at the ellipsoid point `(lat_deg, lon_deg)`:
    /// the frame maps that point by the dot products of its ECEF offset with
    /// the origin's east and north axes, so a horizontal direction there maps
    /// linearly, by these two columns.
    fn north_east_images(&self, lat_deg: f64, lon_deg: f64) -> ([f64; 2], [f64; 2]) {
        let (sp, cp) = lat_deg.to_radians().sin_cos();
        let (sl, cl) = lon_deg.to_radians().sin_cos();
        let east = [-sl, cl, 0.0];
        let north = [-sp * cl, -sp * sl, cp];
        (
            [dot(north, self.east), dot(north, self.north)],
            [dot(east, self.east), dot(east, self.north)],
        )
    }

    /// The planner's heading ψ [rad] (from the x axis toward the y axis,
    /// counter-clockwise from above) of the horizontal direction whose true
    /// heading at `(lat_deg, lon_deg)` is `heading_deg` (clockwise from
    /// geodetic north, as compasses and autopilots give it). At the origin
    /// ψ = 90° − heading; elsewhere local north is turned against the frame's
    /// y axis by about Δλ·sin φ (0.1° at 15 km east of an origin at 45°),
    /// which this takes into account exactly.
    pub fn psi_of_heading_rad(&self, lat_deg: f64, lon_deg: f64, heading_deg: f64) -> f64 {
        let (n, e) = self.north_east_images(lat_deg, lon_deg);
        let (s, c) = heading_deg.to_radians().sin_cos();
        let v = [c * n[0] + s * e[0], c * n[1] + s * e[1]];
        v[1].atan2(v[0])
    }

    /// The true heading [deg, in [0, 360)] at `(lat_deg, lon_deg)` of the
    /// planner's heading `psi_rad`: the inverse of [`Self::psi_of_heading_rad`].
    pub fn heading_of_psi_deg(&self, lat_deg: f64, lon_deg: f64, psi_rad: f64) -> f64 {
        let (n, e) = self.north_east_images(lat_deg, lon_deg);
        let (dy, dx) = psi_rad.sin_cos();
        // (cos h, sin h) ∝ A⁻¹ (dx, dy) with A = [n e] (columns).
        let det = n[0] * e[1] - e[0] * n[1];
        let c = (e[1] * dx - e[0] * dy) / det;
        let s = (-n[1] * dx + n[0] * dy) / det;
        let h = s.atan2(c).to_degrees();
        let h = if h < 0.0 { h + 360.0 } else { h };
        if h >= 360.0 {
            0.0
        } else {
            h
        }
    }

    /// Latitude and longitude [deg] of the planner's `(x, y)` [m]: the
    /// ellipsoid point whose east and north coordinates they are (the inverse
    /// of [`Self::to_local_xy`], exact to floating point). `None` when the
    /// vertical line through `(x, y)` misses the ellipsoid (farther than about
    /// 6000 km from the origin).
    pub fn to_geographic(&self, x_m: f64, y_m: f64) -> Option<(f64, f64)> {
        // P(u) = Q + u·U with Q = O + x·E + y·N; solve (Px² + Py²)/a² + Pz²/b² = 1.
        let q = self.enu_to_ecef([x_m, y_m, 0.0]);
        let a2 = WGS84_A_M * WGS84_A_M;
        let b2 = b_m() * b_m();
        let up = self.up;
        let qa = (up[0] * up[0] + up[1] * up[1]) / a2 + up[2] * up[2] / b2;
        let qb = 2.0 * ((q[0] * up[0] + q[1] * up[1]) / a2 + q[2] * up[2] / b2);
        let qc = (q[0] * q[0] + q[1] * q[1]) / a2 + q[2] * q[2] / b2 - 1.0;
        let disc = qb * qb - 4.0 * qa * qc;
        if disc.is_nan() || disc < 0.0 {
            return None;
        }
        // The root nearer u = 0 (the near side of the ellipsoid), in the form
        // that does not cancel: u = 2c / (−b − √disc) for b ≥ 0-ish.
        let sq = disc.sqrt();
        let u = if qb >= 0.0 {
            (2.0 * qc) / (-qb - sq)
        } else {
            (-qb + sq) / (2.0 * qa)
        };
        let (lat, lon, _) = self.enu_to_geodetic([x_m, y_m, u]);
        Some((lat, lon))
    }
}

/// A UTM zone: number 1–60 and hemisphere.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UtmZone {
    /// Zone number, 1–60.
    pub zone: u8,
    /// True for the northern hemisphere (false northing 0), false for the
    /// southern (false northing 10 000 km).
    pub north: bool,
}

const UTM_K0: f64 = 0.9996;
const UTM_E0_M: f64 = 500_000.0;
const UTM_N0_SOUTH_M: f64 = 10_000_000.0;

struct Kruger {
    big_a: f64,
    alpha: [f64; 3],
    beta: [f64; 3],
    delta: [f64; 3],
    n: f64,
}

fn kruger() -> Kruger {
    let n = WGS84_F / (2.0 - WGS84_F);
    let (n2, n3) = (n * n, n * n * n);
    Kruger {
        big_a: WGS84_A_M / (1.0 + n) * (1.0 + n2 / 4.0 + n2 * n2 / 64.0),
        alpha: [
            n / 2.0 - 2.0 * n2 / 3.0 + 5.0 * n3 / 16.0,
            13.0 * n2 / 48.0 - 3.0 * n3 / 5.0,
            61.0 * n3 / 240.0,
        ],
        beta: [
            n / 2.0 - 2.0 * n2 / 3.0 + 37.0 * n3 / 96.0,
            n2 / 48.0 + n3 / 15.0,
            17.0 * n3 / 480.0,
        ],
        delta: [
            2.0 * n - 2.0 * n2 / 3.0 - 2.0 * n3,
            7.0 * n2 / 3.0 - 8.0 * n3 / 5.0,
            56.0 * n3 / 15.0,
        ],
        n,
    }
}

impl UtmZone {
    /// The zone of an EPSG code: 32601–32660 (WGS 84 / UTM north) or
    /// 32701–32760 (south).
    pub fn from_epsg(code: u32) -> Option<UtmZone> {
        match code {
            32601..=32660 => Some(UtmZone {
                zone: (code - 32600) as u8,
                north: true,
            }),
            32701..=32760 => Some(UtmZone {
                zone: (code - 32700) as u8,
                north: false,
            }),
            _ => None,
        }
    }

    /// Its EPSG code.
    pub fn epsg(&self) -> u32 {
        if self.north {
            32600 + self.zone as u32
        } else {
            32700 + self.zone as u32
        }
    }

    /// Central meridian λ₀ [deg].
    pub fn central_meridian_deg(&self) -> f64 {
        self.zone as f64 * 6.0 - 183.0
    }

    /// Easting and northing [m] of a latitude and longitude [deg].
    pub fn forward(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let k = kruger();
        let phi = lat_deg.to_radians();
        let dl = (lon_deg - self.central_meridian_deg()).to_radians();
        let c = 2.0 * k.n.sqrt() / (1.0 + k.n);
        let t = (phi.sin().atanh() - c * (c * phi.sin()).atanh()).sinh();
        let xi_p = t.atan2(dl.cos());
        let eta_p = (dl.sin() / (1.0 + t * t).sqrt()).atanh();
        let mut e = eta_p;
        let mut n = xi_p;
        for (j, a) in k.alpha.iter().enumerate() {
            let m = 2.0 * (j + 1) as f64;
            e += a * (m * xi_p).cos() * (m * eta_p).sinh();
            n += a * (m * xi_p).sin() * (m * eta_p).cosh();
        }
        let n0 = if self.north { 0.0 } else { UTM_N0_SOUTH_M };
        (UTM_E0_M + UTM_K0 * k.big_a * e, n0 + UTM_K0 * k.big_a * n)
    }

    /// Latitude and longitude [deg] of an easting and northing [m].
    pub fn inverse(&self, easting_m: f64, northing_m: f64) -> (f64, f64) {
        let k = kruger();
        let n0 = if self.north { 0.0 } else { UTM_N0_SOUTH_M };
        let xi = (northing_m - n0) / (UTM_K0 * k.big_a);
        let eta = (easting_m - UTM_E0_M) / (UTM_K0 * k.big_a);
        let mut xi_p = xi;
        let mut eta_p = eta;
        for (j, b) in k.beta.iter().enumerate() {
            let m = 2.0 * (j + 1) as f64;
            xi_p -= b * (m * xi).sin() * (m * eta).cosh();
            eta_p -= b * (m * xi).cos() * (m * eta).sinh();
        }
        let chi = (xi_p.sin() / eta_p.cosh()).asin();
        let mut phi = chi;
        for (j, d) in k.delta.iter().enumerate() {
            phi += d * (2.0 * (j + 1) as f64 * chi).sin();
        }
        let dl = eta_p.sinh().atan2(xi_p.cos());
        (
            phi.to_degrees(),
            self.central_meridian_deg() + dl.to_degrees(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Lla = (f64, f64, f64);
    type Enu = (f64, f64, f64);

    #[test]
    fn ecef_round_trip() {
        for &(lat, lon, h) in &[
            (-33.87, 151.21, 7000.0),
            (36.6, -84.25, 300.0),
            (0.0, 0.0, 0.0),
            (89.5, 10.0, 100.0),
            (-60.0, -179.9, -50.0),
        ] {
            let (la, lo, hh) = ecef_to_geodetic(geodetic_to_ecef(lat, lon, h));
            assert!((la - lat).abs() < 1e-10, "{la} {lat}");
            assert!((lo - lon).abs() < 1e-10);
            assert!((hh - h).abs() < 1e-6, "{hh} {h}");
        }
    }

    #[test]
    fn headings_and_psi_agree_at_the_origin_and_round_trip_away_from_it() {
        let f = LocalFrame::new(45.0, 7.0).unwrap();
        // At the origin: ψ = 90° − heading.
        for h in [0.0, 30.0, 90.0, 181.0, 359.0] {
            let psi = f.psi_of_heading_rad(45.0, 7.0, h).to_degrees();
            let want = 90.0 - h;
            let d = (psi - want + 180.0).rem_euclid(360.0) - 180.0;
            assert!(d.abs() < 1e-9, "{h}: {psi} vs {want}");
        }
        // 15 km east: north is turned by about Δλ·sin φ (clockwise seen on the plane).
        let (lat, lon) = f.to_geographic(15_000.0, 0.0).unwrap();
        let psi_north = f.psi_of_heading_rad(lat, lon, 0.0).to_degrees();
        let convergence = (lon - 7.0) * 45f64.to_radians().sin();
        assert!(
            (90.0 + convergence - psi_north).abs() < 0.002,
            "{psi_north} {convergence}"
        );
        // Round trip far out.
        let (lat, lon) = f.to_geographic(-40_000.0, 60_000.0).unwrap();
        for h in [0.0, 12.5, 179.99, 270.0, 359.5] {
            let psi = f.psi_of_heading_rad(lat, lon, h);
            let back = f.heading_of_psi_deg(lat, lon, psi);
            assert!((back - h).abs() < 1e-9, "{h} -> {psi} -> {back}");
        }
    }

    #[test]
    fn local_frame_round_trip_to_100_km() {
        let f = LocalFrame::new(-33.87, 151.21).unwrap();
        for &(x, y) in &[
            (0.0, 0.0),
            (100_000.0, 0.0),
            (0.0, -100_000.0),
            (70_000.0, 70_000.0),
            (-12_345.6, 98_765.4),
        ] {
            let (lat, lon) = f.to_geographic(x, y).unwrap();
            let (x2, y2) = f.to_local_xy(lat, lon);
            assert!((x2 - x).abs() < 1e-6 && (y2 - y).abs() < 1e-6, "{x2} {y2}");
        }
        assert_eq!(f.to_geographic(0.0, 0.0).map(|p| p.0.round()), Some(-34.0));
        assert!(LocalFrame::new(90.0, 0.0).is_none());
    }

    /// Reference points from PROJ 9 through pyproj 3.7.2 (PROJ 9.5.1), computed once with
    /// (the topocentric conversion of PROJ, origin at h = 0):
    ///
    /// ```text
    /// from pyproj import Transformer
    /// geo2ecef = Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
    /// topo = Transformer.from_pipeline(
    ///   "+proj=pipeline +step +proj=cart +ellps=WGS84 "
    ///   "+step +proj=topocentric +ellps=WGS84 +lat_0=-33.87 +lon_0=151.21 +h_0=0")
    /// for lon, lat, h in pts: print(topo.transform(lon, lat, h))
    /// ```
    #[test]
    fn enu_matches_proj_topocentric() {
        let f = LocalFrame::new(-33.87, 151.21).unwrap();
        // (lat, lon, h) -> (e, n, u) from pyproj.
        for &((lat, lon, h), (e, n, u)) in PROJ_ENU_REFS {
            let [e2, n2, u2] = f.geodetic_to_enu(lat, lon, h);
            assert!(
                (e2 - e).abs() < 0.01 && (n2 - n).abs() < 0.01 && (u2 - u).abs() < 0.01,
                "({lat}, {lon}, {h}): ours ({e2}, {n2}, {u2}), PROJ ({e}, {n}, {u})"
            );
        }
    }

    /// From pyproj 3.7.2 (PROJ 9.5.1) (PROJ's exact transverse Mercator, `+proj=utm`):
    ///
    /// ```text
    /// from pyproj import Transformer
    /// t = Transformer.from_crs("EPSG:4326", f"EPSG:{epsg}", always_xy=True)
    /// print(t.transform(lon, lat))
    /// ```
    #[test]
    fn utm_matches_proj() {
        for &(epsg, lat, lon, e, n) in PROJ_UTM_REFS {
            let z = UtmZone::from_epsg(epsg).unwrap();
            assert_eq!(z.epsg(), epsg);
            let (e2, n2) = z.forward(lat, lon);
            assert!(
                (e2 - e).abs() < 0.01 && (n2 - n).abs() < 0.01,
                "EPSG:{epsg} ({lat}, {lon}): ours ({e2}, {n2}), PROJ ({e}, {n})"
            );
            let (la, lo) = z.inverse(e, n);
            // 1e-7° is 1 cm.
            assert!(
                (la - lat).abs() < 1e-7 && (lo - lon).abs() < 1e-7,
                "{la} {lo}"
            );
        }
        assert!(UtmZone::from_epsg(4326).is_none());
    }

    /// `(lat, lon, h)` → `(e, n, u)` [m], origin (−33.87°, 151.21°, 0 m).
    const PROJ_ENU_REFS: &[(Lla, Enu)] = &[
        ((-33.87, 151.21, 0.0), (-0.0000, 0.0000, 0.0000)),
        ((-33.87, 152.29, 0.0), (99921.3879, -524.8553, -781.9513)),
        ((-34.77, 151.21, 0.0), (0.0000, -99831.2632, -784.1083)),
        ((-33.2, 151.9, 8000.0), (64415.9001, 74188.0794, 7242.9157)),
        ((-34.5, 150.5, 500.0), (-65209.8241, -70112.4789, -219.7120)),
        ((-33.0, 151.21, 7300.0), (0.0000, 96600.7751, 6566.5924)),
    ];
    /// `(EPSG, lat, lon, easting, northing)`.
    const PROJ_UTM_REFS: &[(u32, f64, f64, f64, f64)] = &[
        (32616, 36.6, -84.25, 745987.4565, 4054021.8068),
        (32616, 36.73, -84.41, 731282.8966, 4068048.5572),
        (32756, -33.87, 151.21, 334435.7061, 6250816.3978),
        (32756, -34.77, 150.0, 225437.0356, 6148361.1337),
        (32633, 60.0, 12.5, 360577.9115, 6654046.0238),
        (32601, 0.5, -179.0, 277412.9863, 55298.9491),
    ];
}
