//! Site neighbourhoods `N_i` of eq. (2): the UAV surveys site `s_i` when its
//! position enters `N_i`.
//!
//! Two shapes, as in section 3.2 of the paper: a vertical cylinder with the
//! site at the centre of its bottom base (the paper's experiments: radius
//! 2 km, height 0.5 km), and a sphere centred at the site. Boundaries count as
//! inside. Coordinates are ENU metres.

/// The shape and size of every site's neighbourhood.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NeighbourhoodShape {
    /// Vertical cylinder; the site is the centre of its bottom base.
    Cylinder {
        /// Radius [m].
        radius_m: f64,
        /// Height above the site [m].
        height_m: f64,
    },
    /// Sphere centred at the site.
    Sphere {
        /// Radius [m].
        radius_m: f64,
    },
}

/// One site's neighbourhood `N_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbourhood {
    /// Site position `s_i` [m], ENU.
    pub site_m: [f64; 3],
    /// Shape and size.
    pub shape: NeighbourhoodShape,
}

impl Neighbourhood {
    /// Eq. (2): true when the point `(x, y, z)` [m] lies in `N_i` (boundary included).
    pub fn contains_point(&self, x_m: f64, y_m: f64, z_m: f64) -> bool {
        let [sx, sy, sz] = self.site_m;
        let (dx, dy, dz) = (x_m - sx, y_m - sy, z_m - sz);
        match self.shape {
            // Inside the solid cylinder: within the height band and the radius (squared
            // comparisons: the same set as `distance_to_point_m(..) <= 0`, without two hypots).
            NeighbourhoodShape::Cylinder { radius_m, height_m } => {
                (0.0..=height_m).contains(&dz) && dx * dx + dy * dy <= radius_m * radius_m
            }
            NeighbourhoodShape::Sphere { radius_m } => {
                dx * dx + dy * dy + dz * dz <= radius_m * radius_m
            }
        }
    }

    /// Euclidean distance [m] from the point `(x, y, z)` to the set `N_i`; zero
    /// inside. For the cylinder: distance to the solid cylinder (horizontal
    /// excess over the radius combined with vertical excess outside
    /// `[z_s, z_s + h]`).
    pub fn distance_to_point_m(&self, x_m: f64, y_m: f64, z_m: f64) -> f64 {
        let [sx, sy, sz] = self.site_m;
        match self.shape {
            NeighbourhoodShape::Cylinder { radius_m, height_m } => {
                let horizontal = ((x_m - sx).hypot(y_m - sy) - radius_m).max(0.0);
                let vertical = if z_m < sz {
                    sz - z_m
                } else if z_m > sz + height_m {
                    z_m - sz - height_m
                } else {
                    0.0
                };
                horizontal.hypot(vertical)
            }
            NeighbourhoodShape::Sphere { radius_m } => {
                ((x_m - sx).powi(2) + (y_m - sy).powi(2) + (z_m - sz).powi(2)).sqrt() - radius_m
            }
        }
        .max(0.0)
    }

    /// A lower bound [m] on the distance between any point of `self` and any
    /// point of `other` (exact for two spheres; for cylinders the distance
    /// between horizontal discs combined with the gap between the height
    /// intervals, which is exact for vertical cylinders).
    pub fn least_distance_to_m(&self, other: &Neighbourhood) -> f64 {
        let (a, b) = (self.site_m, other.site_m);
        let horizontal_centres = (a[0] - b[0]).hypot(a[1] - b[1]);
        match (self.shape, other.shape) {
            (
                NeighbourhoodShape::Cylinder {
                    radius_m: ra,
                    height_m: ha,
                },
                NeighbourhoodShape::Cylinder {
                    radius_m: rb,
                    height_m: hb,
                },
            ) => {
                let horizontal = (horizontal_centres - ra - rb).max(0.0);
                let vertical = interval_gap(a[2], a[2] + ha, b[2], b[2] + hb);
                horizontal.hypot(vertical)
            }
            _ => {
                // Bounding-sphere bound: every point of a shape lies within its
                // circumscribed ball, so centre distance minus the two ball radii
                // is a valid lower bound.
                let (ca, ra) = self.bounding_ball();
                let (cb, rb) = other.bounding_ball();
                let d =
                    ((ca[0] - cb[0]).powi(2) + (ca[1] - cb[1]).powi(2) + (ca[2] - cb[2]).powi(2))
                        .sqrt();
                (d - ra - rb).max(0.0)
            }
        }
    }

    /// Centre and radius [m] of a ball containing the neighbourhood.
    pub fn bounding_ball(&self) -> ([f64; 3], f64) {
        let [sx, sy, sz] = self.site_m;
        match self.shape {
            NeighbourhoodShape::Cylinder { radius_m, height_m } => (
                [sx, sy, sz + 0.5 * height_m],
                radius_m.hypot(0.5 * height_m),
            ),
            NeighbourhoodShape::Sphere { radius_m } => (self.site_m, radius_m),
        }
    }
}

/// Gap [m] between the intervals `[a0, a1]` and `[b0, b1]`; zero if they overlap.
fn interval_gap(a0: f64, a1: f64, b0: f64, b1: f64) -> f64 {
    (b0 - a1).max(a0 - b1).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder() -> Neighbourhood {
        Neighbourhood {
            site_m: [1000.0, 2000.0, 7000.0],
            shape: NeighbourhoodShape::Cylinder {
                radius_m: 2000.0,
                height_m: 500.0,
            },
        }
    }

    #[test]
    fn cylinder_contains_its_bottom_base_centre_and_top_rim() {
        let n = cylinder();
        assert!(n.contains_point(1000.0, 2000.0, 7000.0));
        assert!(n.contains_point(3000.0, 2000.0, 7500.0));
        assert!(!n.contains_point(3000.1, 2000.0, 7200.0));
        assert!(!n.contains_point(1000.0, 2000.0, 7500.1));
        assert!(!n.contains_point(1000.0, 2000.0, 6999.9));
    }

    #[test]
    fn cylinder_distance_golden() {
        // 3 km east of the axis and 400 m above the top: (1000, 400) ⇒ √(1000² + 400²) = 1077.03 m.
        let d = cylinder().distance_to_point_m(4000.0, 2000.0, 7900.0);
        assert!((d - 1077.033).abs() < 1e-3, "{d}");
    }

    #[test]
    fn sphere_membership_and_distance() {
        let n = Neighbourhood {
            site_m: [0.0, 0.0, 0.0],
            shape: NeighbourhoodShape::Sphere { radius_m: 100.0 },
        };
        assert!(n.contains_point(60.0, 80.0, 0.0));
        assert!(!n.contains_point(60.0, 80.0, 1.0));
        assert!((n.distance_to_point_m(0.0, 0.0, 300.0) - 200.0).abs() < 1e-12);
    }

    #[test]
    fn least_distance_is_a_lower_bound_on_sampled_point_pairs() {
        // Seeded brute force: sample points inside each shape, the minimum pairwise
        // distance must never be below the bound.
        let a = cylinder();
        let shapes = [
            Neighbourhood {
                site_m: [9000.0, 1000.0, 7600.0],
                shape: a.shape,
            },
            Neighbourhood {
                site_m: [4000.0, 2500.0, 6200.0],
                shape: NeighbourhoodShape::Sphere { radius_m: 1500.0 },
            },
        ];
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for b in shapes {
            let bound = a.least_distance_to_m(&b);
            let mut best = f64::INFINITY;
            let pts = |n: &Neighbourhood, next: &mut dyn FnMut() -> f64| -> Vec<[f64; 3]> {
                let (c, r) = n.bounding_ball();
                let mut v = Vec::new();
                while v.len() < 400 {
                    let p = [
                        c[0] + r * (2.0 * next() - 1.0),
                        c[1] + r * (2.0 * next() - 1.0),
                        c[2] + r * (2.0 * next() - 1.0),
                    ];
                    if n.contains_point(p[0], p[1], p[2]) {
                        v.push(p);
                    }
                }
                v
            };
            let pa = pts(&a, &mut next);
            let pb = pts(&b, &mut next);
            for p in &pa {
                for q in &pb {
                    best = best.min(
                        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2))
                            .sqrt(),
                    );
                }
            }
            assert!(bound <= best + 1e-9, "bound {bound} > sampled {best}");
        }
    }
}
