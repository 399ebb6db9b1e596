//! A deterministic synthetic mountain range.
//!
//! ```text
//! h(x, y) = base + Σ_peaks  H exp(−r² / (2R²))          r = distance to the peak centre
//!                + Σ_ridges H exp(−d² / (2W²))          d = distance to the ridge segment
//!                + A · fbm(x / λ, y / λ)
//! ```
//!
//! `fbm` is 4 octaves of value noise with lacunarity 2 and gain 0.5,
//! normalised by `1 + ½ + ¼ + ⅛` so that it lies in [−1, 1]. Value noise of
//! octave `o` puts a value in [−1, 1) on every integer lattice point, from a
//! splitmix64 hash of `(seed, o, ix, iy)`, and blends the four around a
//! point with the smoothstep `t²(3 − 2t)` in each axis.
//!
//! No random-number crate and no platform maths: the hash is integer
//! arithmetic, and the exponential is [`deterministic_exp`] (range
//! reduction and a fixed polynomial, only IEEE-754 `+ − × /`, which Rust
//! evaluates without contraction), so the same parameters give
//! byte-identical heights on every platform.
//!
//! The grid is sampled without the peak and ridge terms that are too small
//! to change the sum (a tower 3 km away on a 6 km plateau): a term is
//! skipped only where adding it would round back to the same partial sum,
//! so the heights are those of every term, bit for bit. The threshold uses
//! the platform's `ln` with a margin far above its error; whichever side
//! of it a term falls, the sum is the same.

use crate::error::{WorldError, MAX_GRID_NODES};
use crate::height_field::HeightField;

/// A Gaussian peak: `height_m · exp(−r² / (2 radius_m²))` added to the base.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Peak {
    /// x of the summit [m].
    pub x_m: f64,
    /// y of the summit [m].
    pub y_m: f64,
    /// Height added at the summit [m] (negative makes a basin).
    pub height_m: f64,
    /// Standard deviation of the Gaussian [m] (> 0).
    pub radius_m: f64,
}

/// A ridge with a Gaussian cross-section along the segment from
/// `(x0_m, y0_m)` to `(x1_m, y1_m)`: `height_m · exp(−d² / (2 half_width_m²))`
/// with `d` the distance to the segment (so its ends are rounded).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Ridge {
    /// x of the first end [m].
    pub x0_m: f64,
    /// y of the first end [m].
    pub y0_m: f64,
    /// x of the second end [m].
    pub x1_m: f64,
    /// y of the second end [m].
    pub y1_m: f64,
    /// Height added on the crest [m].
    pub height_m: f64,
    /// Standard deviation of the cross-section [m] (> 0).
    pub half_width_m: f64,
}

/// The parameters of a synthetic range and the grid to sample it on.
///
/// The grid's south-west node is `(x_min_m, y_min_m)`; it has
/// `⌊width_m / cell_size_m⌋ + 1` columns and `⌊depth_m / cell_size_m⌋ + 1`
/// rows (a width that is a multiple of the cell size ends exactly on a node).
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticRange {
    /// x of the south-west node [m].
    pub x_min_m: f64,
    /// y of the south-west node [m].
    pub y_min_m: f64,
    /// East–west extent [m].
    pub width_m: f64,
    /// South–north extent [m].
    pub depth_m: f64,
    /// Node spacing [m].
    pub cell_size_m: f64,
    /// Height of the plain the mountains stand on [m above sea level].
    pub base_height_m: f64,
    /// Gaussian peaks.
    pub peaks: Vec<Peak>,
    /// Gaussian ridges.
    pub ridges: Vec<Ridge>,
    /// Amplitude A of the noise [m] (the noise is in [−A, A]).
    pub noise_amplitude_m: f64,
    /// Wavelength λ of the noise's first octave [m] (lattice spacing).
    pub noise_wavelength_m: f64,
    /// Seed of the noise.
    pub seed: u64,
}

/// Octaves of the fractal noise.
pub const NOISE_OCTAVES: u32 = 4;

/// The splitmix64 finaliser: a bijective 64-bit mix.
#[inline]
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The lattice value in [−1, 1) of `(seed, octave, ix, iy)`.
#[inline]
pub fn lattice_value(seed: u64, octave: u32, ix: i64, iy: i64) -> f64 {
    let mut h = splitmix64(seed);
    h = splitmix64(h ^ octave as u64);
    h = splitmix64(h ^ ix as u64);
    h = splitmix64(h ^ iy as u64);
    // 53 random bits to [0, 1), then to [−1, 1).
    (h >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
}

#[inline]
fn smoothstep(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

/// Value noise of one octave at `(u, v)` (lattice units), in [−1, 1].
pub fn value_noise(seed: u64, octave: u32, u: f64, v: f64) -> f64 {
    value_noise_with(crate::rounding::floor_by_cast, seed, octave, u, v)
}

/// [`value_noise`] with the lattice cell found by `floor`. Truncation and
/// `f64::floor` give the same bits: they differ only in the sign of a zero
/// cell corner, whose index is 0 either way and whose fraction `u − (±0)` is
/// a zero of either sign, which the smoothstep squares away (tested).
#[inline(always)]
fn value_noise_with(floor: fn(f64) -> f64, seed: u64, octave: u32, u: f64, v: f64) -> f64 {
    let fu = floor(u);
    let fv = floor(v);
    let (ix, iy) = (fu as i64, fv as i64);
    let (su, sv) = (smoothstep(u - fu), smoothstep(v - fv));
    let v00 = lattice_value(seed, octave, ix, iy);
    let v10 = lattice_value(seed, octave, ix.wrapping_add(1), iy);
    let v01 = lattice_value(seed, octave, ix, iy.wrapping_add(1));
    let v11 = lattice_value(seed, octave, ix.wrapping_add(1), iy.wrapping_add(1));
    let south = v00 + (v10 - v00) * su;
    let north = v01 + (v11 - v01) * su;
    south + (north - south) * sv
}

/// Fractal Brownian motion: [`NOISE_OCTAVES`] octaves of [`value_noise`],
/// lacunarity 2, gain 0.5, divided by the sum of the gains, so in [−1, 1].
pub fn fbm(seed: u64, u: f64, v: f64) -> f64 {
    let mut sum = 0.0;
    let mut norm = 0.0;
    let mut amplitude = 1.0;
    let mut frequency = 1.0;
    for octave in 0..NOISE_OCTAVES {
        sum += amplitude * value_noise(seed, octave, u * frequency, v * frequency);
        norm += amplitude;
        amplitude *= 0.5;
        frequency *= 2.0;
    }
    sum / norm
}

/// `exp(x)` from IEEE-754 basic operations only, so bit-identical on every
/// platform: `x = k ln 2 + r` with `|r| ≤ ln 2 / 2`, a degree-13 Taylor
/// polynomial of `e^r` (relative error < 1e-15), and an exact scaling by
/// `2^k`. Returns 0 below −745 and +∞ above 709.
pub fn deterministic_exp(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x < -745.0 {
        return 0.0;
    }
    if x > 709.0 {
        return f64::INFINITY;
    }
    const INV_LN2: f64 = std::f64::consts::LOG2_E;
    // Truncation by a saturating cast (|k| ≤ 1075 here), not the `trunc` call the
    // baseline x86-64 instruction set needs: the same k, but +0 where `trunc` gives
    // −0, which leaves r and the result unchanged (x − 0·c is x either way, and a
    // zero r of either sign gives the same polynomial).
    let k = (x * INV_LN2 + if x < 0.0 { -0.5 } else { 0.5 }) as i64 as f64;
    exp_reduced(x, k)
}

/// `e^x` from its reduction `k` (the integer nearest `x / ln 2`, as a float):
/// `x = k ln 2 + r`, the degree-13 Taylor polynomial of `e^r`, scaled by `2^k`.
fn exp_reduced(x: f64, k: f64) -> f64 {
    // ln 2 split as in fdlibm: LN2_HI has its low 32 bits zero, so k·LN2_HI
    // is exact for |k| < 2^20.
    const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // Horner's rule for Σ_{n=0}^{13} r^n / n!.
    let mut p = 1.0 / 6_227_020_800.0; // 1/13!
    let inverse_factorials = [
        1.0 / 479_001_600.0,
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5_040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ];
    for c in inverse_factorials {
        p = p * r + c;
    }
    // Scale by 2^k in two exact steps (k may be −1075 … 1023 here).
    let k = k as i64;
    let half = k / 2;
    p * pow2(half) * pow2(k - half)
}

/// `2^k` for `−1022 ≤ k ≤ 1023` built from its bits (exact).
fn pow2(k: i64) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// Squared distance from point `p` to the segment from `a` to `b` (x, y) [m²].
fn squared_distance_to_segment(
    (px, py): (f64, f64),
    (ax, ay): (f64, f64),
    (bx, by): (f64, f64),
) -> f64 {
    let (dx, dy) = (bx - ax, by - ay);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((px - ax) * dx + (py - ay) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (px - ax - t * dx, py - ay - t * dy);
    ex * ex + ey * ey
}

/// What decides that a term `H·exp(q)` cannot change a partial sum `h`.
///
/// Rounding to nearest leaves `h` unchanged when `|t| < 2^(e−54)`, half the
/// spacing of the floats next to `h` on either side (`2^e ≤ |h| < 2^(e+1)`,
/// the spacing below a power of two being half the one above), which holds
/// when `|t| ≤ 2^(e−55)`. A term is skipped when
/// `q < (e − 55) ln 2 − ln|H| − 10⁻³`: then `|H| e^q ≤ 2^(e−55) e^(−10⁻³)`,
/// and the margin covers [`deterministic_exp`]'s relative error (< 10⁻¹⁵),
/// the product's rounding and the error of `ln` and of the threshold's own
/// arithmetic, all below 10⁻¹². Where the result would be subnormal the
/// absolute errors (≤ 2⁻¹⁰⁷⁴ |H|) are far below `10⁻³·2^(e−55)` because a
/// skip needs `e ≥ −900` and `|H| ≤ 10³⁰`; a zero, infinite or NaN `h` or `H`
/// skips nothing. So a skipped term would have left `h` as it was, bit for
/// bit, and the next term sees the same partial sum either way (tested:
/// `skipping_negligible_terms_keeps_every_height_to_the_bit`).
struct NegligibleTerms {
    /// `ln|H| + 10⁻³` of each peak (+∞: never skipped).
    peak_log_heights: Vec<f64>,
    /// The same for each ridge.
    ridge_log_heights: Vec<f64>,
    /// `(e − 55) ln 2` of the base when the partial sum never falls below it
    /// (a positive base, no negative term), else −∞: what a whole grid row
    /// may leave out is judged against it ([`SyntheticRange::peaks_not_negligible_on_row`]).
    row_exponent_below: f64,
}

impl NegligibleTerms {
    fn of(range: &SyntheticRange) -> Self {
        fn log_height(h: f64) -> f64 {
            let a = h.abs();
            if a > 0.0 && a <= 1e30 {
                a.ln() + 1e-3
            } else {
                f64::INFINITY
            }
        }
        NegligibleTerms {
            peak_log_heights: range.peaks.iter().map(|p| log_height(p.height_m)).collect(),
            ridge_log_heights: range
                .ridges
                .iter()
                .map(|r| log_height(r.height_m))
                .collect(),
            row_exponent_below: if range.base_height_m > 0.0
                && range.peaks.iter().all(|p| p.height_m >= 0.0)
                && range.ridges.iter().all(|r| r.height_m >= 0.0)
            {
                negligible_exponent_below(range.base_height_m)
            } else {
                f64::NEG_INFINITY
            },
        }
    }
}

/// `(e − 55) ln 2` for the partial sum `h` with `2^e ≤ |h| < 2^(e+1)`, `e` from
/// its bits; −∞ (nothing negligible) unless `h` is finite with `e ≥ −900`.
fn negligible_exponent_below(h: f64) -> f64 {
    let biased = ((h.to_bits() >> 52) & 0x7ff) as i64;
    if (1023 - 900..0x7ff).contains(&biased) {
        (biased - 1023 - 55) as f64 * std::f64::consts::LN_2
    } else {
        f64::NEG_INFINITY
    }
}

fn check_finite(name: &'static str, value: f64) -> Result<(), WorldError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(WorldError::InvalidParameter {
            name,
            value,
            allowed: "a finite number",
        })
    }
}

fn check_positive(name: &'static str, value: f64) -> Result<(), WorldError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(WorldError::InvalidParameter {
            name,
            value,
            allowed: "a finite number greater than 0",
        })
    }
}

impl SyntheticRange {
    /// The rough 10 km × 8 km range (50 m cells, three peaks of 0.9–1.3 km, a
    /// 600 m diagonal ridge, 150 m noise at 700 m) on which the shadow map is
    /// compared with the brute-force ray march, in the tests and in the
    /// `line of sight` benchmarks, so that both measure the same terrain.
    pub fn rough_shadow_test_range() -> SyntheticRange {
        SyntheticRange {
            x_min_m: 0.0,
            y_min_m: 0.0,
            width_m: 10_000.0,
            depth_m: 8_000.0,
            cell_size_m: 50.0,
            base_height_m: 200.0,
            peaks: vec![
                Peak {
                    x_m: 3000.0,
                    y_m: 4000.0,
                    height_m: 1300.0,
                    radius_m: 700.0,
                },
                Peak {
                    x_m: 7000.0,
                    y_m: 2500.0,
                    height_m: 900.0,
                    radius_m: 400.0,
                },
                Peak {
                    x_m: 6500.0,
                    y_m: 6000.0,
                    height_m: 1000.0,
                    radius_m: 500.0,
                },
            ],
            ridges: vec![Ridge {
                x0_m: 1000.0,
                y0_m: 1000.0,
                x1_m: 9000.0,
                y1_m: 7000.0,
                height_m: 600.0,
                half_width_m: 200.0,
            }],
            noise_amplitude_m: 150.0,
            noise_wavelength_m: 700.0,
            seed: 77,
        }
    }

    /// The analytic height [m] at `(x, y)` [m]: the formula of the module
    /// documentation, evaluated anywhere (also off the grid), every term.
    pub fn height_at_analytic_m(&self, x_m: f64, y_m: f64) -> f64 {
        self.height_with_skips_m(None, x_m, y_m)
    }

    /// The analytic height, skipping (with `Some`) every peak and ridge term
    /// that cannot change the sum so far: the same bits as every term (see
    /// [`NegligibleTerms`]). With `Some`, only the peaks of `row_peaks` (in
    /// order) are looked at, those [`Self::peaks_not_negligible_on_row`]
    /// keeps for the point's `y`.
    fn height_with_skips_m(
        &self,
        skips: Option<(&NegligibleTerms, &[usize])>,
        x_m: f64,
        y_m: f64,
    ) -> f64 {
        let mut h = self.base_height_m;
        let mut below = skips.map_or(f64::NEG_INFINITY, |_| negligible_exponent_below(h));
        let mut add_peak = |i: usize, h: &mut f64| {
            let p = &self.peaks[i];
            let (dx, dy) = (x_m - p.x_m, y_m - p.y_m);
            let q = -(dx * dx + dy * dy) / (2.0 * p.radius_m * p.radius_m);
            if let Some((s, _)) = skips {
                if q < below - s.peak_log_heights[i] {
                    return;
                }
            }
            *h += p.height_m * deterministic_exp(q);
            if skips.is_some() {
                below = negligible_exponent_below(*h);
            }
        };
        match skips {
            Some((_, row_peaks)) => row_peaks.iter().for_each(|&i| add_peak(i, &mut h)),
            None => (0..self.peaks.len()).for_each(|i| add_peak(i, &mut h)),
        }
        let mut below = skips.map_or(f64::NEG_INFINITY, |_| negligible_exponent_below(h));
        for (i, r) in self.ridges.iter().enumerate() {
            let d2 = squared_distance_to_segment((x_m, y_m), (r.x0_m, r.y0_m), (r.x1_m, r.y1_m));
            let q = -d2 / (2.0 * r.half_width_m * r.half_width_m);
            if let Some((s, _)) = skips {
                if q < below - s.ridge_log_heights[i] {
                    continue;
                }
            }
            h += r.height_m * deterministic_exp(q);
            if skips.is_some() {
                below = negligible_exponent_below(h);
            }
        }
        if self.noise_amplitude_m != 0.0 {
            h += self.noise_amplitude_m
                * fbm(
                    self.seed,
                    x_m / self.noise_wavelength_m,
                    y_m / self.noise_wavelength_m,
                );
        }
        h
    }

    /// The peaks that may matter somewhere on the grid row at `y_m` [m], in
    /// order: all of them, unless the base is positive and no peak or ridge
    /// is negative, when the partial sum never falls below the base. Then a
    /// peak whose term is negligible against the base even straight across
    /// the row (`q ≤ −dy²/(2R²)` at every node of it, since `dx² ≥ 0` and
    /// rounding is monotone) is negligible against every partial sum of
    /// every node of the row, and [`Self::height_with_skips_m`] would skip it
    /// there: leaving it out changes no height.
    fn peaks_not_negligible_on_row(&self, y_m: f64, skips: &NegligibleTerms) -> Vec<usize> {
        let below_base = skips.row_exponent_below;
        (0..self.peaks.len())
            .filter(|&i| {
                let p = &self.peaks[i];
                let dy = y_m - p.y_m;
                let q_row = -(dy * dy) / (2.0 * p.radius_m * p.radius_m);
                // Kept unless surely negligible (a NaN keeps it).
                let negligible = q_row < below_base - skips.peak_log_heights[i];
                !negligible
            })
            .collect()
    }

    /// Node columns and rows of the grid.
    pub fn grid_dimensions(&self) -> Result<(usize, usize), WorldError> {
        check_positive("cell_size_m", self.cell_size_m)?;
        check_positive("width_m", self.width_m)?;
        check_positive("depth_m", self.depth_m)?;
        let cols = (self.width_m / self.cell_size_m + 1e-9).floor() + 1.0;
        let rows = (self.depth_m / self.cell_size_m + 1e-9).floor() + 1.0;
        if cols * rows > MAX_GRID_NODES as f64 {
            return Err(WorldError::GridTooLarge {
                ncols: cols as u64,
                nrows: rows as u64,
                max_nodes: MAX_GRID_NODES,
            });
        }
        if cols < 2.0 || rows < 2.0 {
            return Err(WorldError::GridTooSmall {
                ncols: cols as u64,
                nrows: rows as u64,
            });
        }
        Ok((cols as usize, rows as usize))
    }

    /// Checks every parameter: finite numbers, positive sizes, radii,
    /// half-widths and noise wavelength, and a grid of 2×2 to
    /// [`MAX_GRID_NODES`] nodes.
    pub fn validate(&self) -> Result<(), WorldError> {
        check_finite("x_min_m", self.x_min_m)?;
        check_finite("y_min_m", self.y_min_m)?;
        check_finite("base_height_m", self.base_height_m)?;
        for p in &self.peaks {
            check_finite("peaks[].x_m", p.x_m)?;
            check_finite("peaks[].y_m", p.y_m)?;
            check_finite("peaks[].height_m", p.height_m)?;
            check_positive("peaks[].radius_m", p.radius_m)?;
        }
        for r in &self.ridges {
            check_finite("ridges[].x0_m", r.x0_m)?;
            check_finite("ridges[].y0_m", r.y0_m)?;
            check_finite("ridges[].x1_m", r.x1_m)?;
            check_finite("ridges[].y1_m", r.y1_m)?;
            check_finite("ridges[].height_m", r.height_m)?;
            check_positive("ridges[].half_width_m", r.half_width_m)?;
        }
        check_finite("noise_amplitude_m", self.noise_amplitude_m)?;
        if self.noise_amplitude_m != 0.0 {
            check_positive("noise_wavelength_m", self.noise_wavelength_m)?;
        }
        self.grid_dimensions().map(|_| ())
    }

    /// Samples the range on its grid (after [`Self::validate`]).
    pub fn generate_height_field(&self) -> Result<HeightField, WorldError> {
        self.validate()?;
        let (ncols, nrows) = self.grid_dimensions()?;
        let skips = NegligibleTerms::of(self);
        // Bands of rows, one per worker thread (the same heights on any
        // number: a node's height is a function of its coordinates).
        let threads = crate::worker_threads();
        let field = HeightField::from_fn_on_threads(
            (self.x_min_m, self.y_min_m, self.cell_size_m),
            (ncols, nrows),
            threads,
            || {
                // The row's peaks, found again whenever a node of another row is asked.
                let mut row: Option<(u64, Vec<usize>)> = None;
                let skips = &skips;
                move |x: f64, y: f64| {
                    if row.as_ref().is_none_or(|(bits, _)| *bits != y.to_bits()) {
                        row = Some((y.to_bits(), self.peaks_not_negligible_on_row(y, skips)));
                    }
                    let peaks = row.as_ref().map_or(&[][..], |(_, p)| p);
                    self.height_with_skips_m(Some((skips, peaks)), x, y)
                }
            },
        )?;
        Ok(field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn single_peak() -> SyntheticRange {
        SyntheticRange {
            x_min_m: 0.0,
            y_min_m: 0.0,
            width_m: 1000.0,
            depth_m: 1000.0,
            cell_size_m: 100.0,
            base_height_m: 100.0,
            peaks: vec![Peak {
                x_m: 0.0,
                y_m: 0.0,
                height_m: 1000.0,
                radius_m: 500.0,
            }],
            ridges: vec![],
            noise_amplitude_m: 0.0,
            noise_wavelength_m: 1.0,
            seed: 0,
        }
    }

    fn rough(seed: u64) -> SyntheticRange {
        SyntheticRange {
            x_min_m: -2000.0,
            y_min_m: 500.0,
            width_m: 3000.0,
            depth_m: 2000.0,
            cell_size_m: 50.0,
            base_height_m: 300.0,
            peaks: vec![Peak {
                x_m: -500.0,
                y_m: 1500.0,
                height_m: 900.0,
                radius_m: 400.0,
            }],
            ridges: vec![Ridge {
                x0_m: -2000.0,
                y0_m: 600.0,
                x1_m: 1000.0,
                y1_m: 2400.0,
                height_m: 500.0,
                half_width_m: 200.0,
            }],
            noise_amplitude_m: 120.0,
            noise_wavelength_m: 700.0,
            seed,
        }
    }

    #[test]
    fn single_peak_golden() {
        // At (300, 400): r² = 300² + 400² = 250 000 = R² (R = 500), so
        // r²/(2R²) = 1/2 and h = 100 + 1000·e^(−1/2)
        //   = 100 + 1000 · 0.606 530 659 712 633 4 = 706.530 659 712 633 4 m.
        let range = single_peak();
        let h = range.height_at_analytic_m(300.0, 400.0);
        assert!((h - 706.530_659_712_633_4).abs() < 1e-9, "{h}");
        // The grid node (3, 4) is at (300, 400): the same value in f32.
        let field = range.generate_height_field().unwrap();
        assert_eq!((field.ncols(), field.nrows()), (11, 11));
        assert_eq!(
            field.node_height_m(3, 4),
            706.530_659_712_633_4_f64 as f32 as f64
        );
        // Summit: base + H.
        assert_eq!(field.node_height_m(0, 0), 1100.0);
    }

    #[test]
    fn ridge_golden() {
        // A ridge along y = 0 from x = 0 to 1000, H = 200, W = 50, no base:
        // beside its middle at distance 50 m: 200·e^(−1/2); beyond its end,
        // at (1100, 0) the distance is 100 m: 200·e^(−2).
        let range = SyntheticRange {
            base_height_m: 0.0,
            peaks: vec![],
            ridges: vec![Ridge {
                x0_m: 0.0,
                y0_m: 0.0,
                x1_m: 1000.0,
                y1_m: 0.0,
                height_m: 200.0,
                half_width_m: 50.0,
            }],
            ..single_peak()
        };
        assert!((range.height_at_analytic_m(500.0, 50.0) - 200.0 * (-0.5f64).exp()).abs() < 1e-9);
        assert!((range.height_at_analytic_m(1100.0, 0.0) - 200.0 * (-2.0f64).exp()).abs() < 1e-9);
        assert!((range.height_at_analytic_m(400.0, 0.0) - 200.0).abs() < 1e-12);
    }

    /// The grid's evaluation skips the peak and ridge terms that cannot
    /// change the partial sum; every height it gives is, bit for bit, the
    /// one of every term: random ranges (heights of either sign from 10⁻²⁰ m
    /// to 10⁶ m, bases of zero, −0, tiny and large) at random points from on
    /// a summit to far beyond where its term underflows, so that many terms
    /// lie near the skip's threshold.
    #[test]
    fn skipping_negligible_terms_keeps_every_height_to_the_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut skipped = 0usize;
        let mut terms = 0usize;
        let mut rows_kept = 0usize;
        for case in 0..400 {
            // Half the cases with every height positive, so that whole rows leave peaks out.
            let all_positive = case % 4 >= 2;
            let magnitude = |rng: &mut rand_chacha::ChaCha8Rng| {
                let m = 10f64.powf(rng.random_range(-20.0..6.0));
                if !all_positive && rng.random_bool(0.3) {
                    -m
                } else {
                    m
                }
            };
            let base = match case % 5 {
                0 => 0.0,
                1 => -0.0,
                2 => 1e-300,
                _ => magnitude(&mut rng),
            };
            let range = SyntheticRange {
                base_height_m: base,
                peaks: (0..rng.random_range(1..12))
                    .map(|_| Peak {
                        x_m: rng.random_range(-5e3..5e3),
                        y_m: rng.random_range(-5e3..5e3),
                        height_m: magnitude(&mut rng),
                        radius_m: 10f64.powf(rng.random_range(1.0..3.5)),
                    })
                    .collect(),
                ridges: (0..rng.random_range(0..4))
                    .map(|_| Ridge {
                        x0_m: rng.random_range(-5e3..5e3),
                        y0_m: rng.random_range(-5e3..5e3),
                        x1_m: rng.random_range(-5e3..5e3),
                        y1_m: rng.random_range(-5e3..5e3),
                        height_m: magnitude(&mut rng),
                        half_width_m: 10f64.powf(rng.random_range(1.0..3.0)),
                    })
                    .collect(),
                noise_amplitude_m: if case % 2 == 0 { 0.0 } else { 50.0 },
                ..single_peak()
            };
            let skips = NegligibleTerms::of(&range);
            for _ in 0..300 {
                // Around a random peak, at distances spread over decades.
                let p = range.peaks[rng.random_range(0..range.peaks.len())];
                let r = p.radius_m * 10f64.powf(rng.random_range(-1.0..1.5));
                let a = rng.random_range(0.0..std::f64::consts::TAU);
                let (x, y) = (p.x_m + r * a.cos(), p.y_m + r * a.sin());
                let every = range.height_at_analytic_m(x, y);
                let row_peaks = range.peaks_not_negligible_on_row(y, &skips);
                rows_kept += row_peaks.len();
                let fast = range.height_with_skips_m(Some((&skips, &row_peaks)), x, y);
                assert_eq!(fast.to_bits(), every.to_bits(), "case {case} at ({x}, {y})");
                // Count the skips the same way the evaluation decides them.
                let mut h = range.base_height_m;
                for (i, p) in range.peaks.iter().enumerate() {
                    let (dx, dy) = (x - p.x_m, y - p.y_m);
                    let q = -(dx * dx + dy * dy) / (2.0 * p.radius_m * p.radius_m);
                    terms += 1;
                    if q < negligible_exponent_below(h) - skips.peak_log_heights[i] {
                        skipped += 1;
                    } else {
                        h += p.height_m * deterministic_exp(q);
                    }
                }
            }
        }
        // The test means something only if many terms were skipped and many not,
        // and whole rows left peaks out.
        assert!(
            skipped > terms / 10 && skipped < terms * 9 / 10,
            "{skipped} of {terms}"
        );
        assert!(rows_kept < terms * 9 / 10, "{rows_kept} of {terms}");

        // A basin brings the sum from 100 m down to about 1 m before a tiny peak
        // whose term (1e-12 e^-8 m) is negligible against 100 m but not against
        // 1 m: no row may leave that peak out.
        let basin_then_tiny = SyntheticRange {
            base_height_m: 100.0,
            peaks: vec![
                Peak {
                    x_m: 0.0,
                    y_m: 0.0,
                    height_m: -99.0,
                    radius_m: 1e5,
                },
                Peak {
                    x_m: 0.0,
                    y_m: 0.0,
                    height_m: 1e-12,
                    radius_m: 100.0,
                },
            ],
            ridges: vec![],
            noise_amplitude_m: 0.0,
            ..single_peak()
        };
        let skips = NegligibleTerms::of(&basin_then_tiny);
        let row_peaks = basin_then_tiny.peaks_not_negligible_on_row(400.0, &skips);
        assert_eq!(row_peaks, [0, 1]);
        let every = basin_then_tiny.height_at_analytic_m(0.0, 400.0);
        let fast = basin_then_tiny.height_with_skips_m(Some((&skips, &row_peaks)), 0.0, 400.0);
        assert_eq!(fast.to_bits(), every.to_bits());
        // The tiny peak's term does change the sum here.
        let without_tiny = SyntheticRange {
            peaks: basin_then_tiny.peaks[..1].to_vec(),
            ..basin_then_tiny.clone()
        };
        assert_ne!(without_tiny.height_at_analytic_m(0.0, 400.0), every);
    }

    /// The built-in-like case the skip is for: a tower field on a high
    /// plateau, whose far towers' terms are below the plateau's rounding.
    #[test]
    fn a_tower_field_on_a_plateau_gives_the_same_grid_as_every_term() {
        let range = SyntheticRange {
            x_min_m: 0.0,
            y_min_m: 0.0,
            width_m: 12_000.0,
            depth_m: 9_000.0,
            cell_size_m: 50.0,
            base_height_m: 6_000.0,
            peaks: (0..12)
                .map(|i| Peak {
                    x_m: 1_500.0 + 3_000.0 * (i % 4) as f64,
                    y_m: 1_500.0 + 3_000.0 * (i / 4) as f64,
                    height_m: 4_000.0,
                    radius_m: 250.0,
                })
                .collect(),
            ridges: vec![],
            noise_amplitude_m: 120.0,
            noise_wavelength_m: 2_500.0,
            seed: 2021,
        };
        let field = range.generate_height_field().unwrap();
        for row in 0..field.nrows() {
            for col in 0..field.ncols() {
                let (x, y) = (col as f64 * 50.0, row as f64 * 50.0);
                assert_eq!(
                    field.node_height_m(col, row),
                    range.height_at_analytic_m(x, y) as f32 as f64,
                    "node ({col}, {row})"
                );
            }
        }
    }

    /// Value noise with its cells found by truncation is, bit for bit, the
    /// noise with `f64::floor`: around zero (both zeros), at and next to
    /// integers of either sign, and at random points of every magnitude.
    #[test]
    fn value_noise_by_truncation_gives_the_bits_of_floor() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let mut coordinates = vec![0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 2.5e15, -7e15, 1e300];
        for _ in 0..20_000 {
            let x = rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-3..17));
            coordinates.extend([x, x.round(), x.round().next_up(), x.round().next_down()]);
        }
        for (i, &u) in coordinates.iter().enumerate() {
            let v = coordinates[(i * 7919 + 13) % coordinates.len()];
            for octave in 0..NOISE_OCTAVES {
                assert_eq!(
                    value_noise(2021, octave, u, v).to_bits(),
                    value_noise_with(f64::floor, 2021, octave, u, v).to_bits(),
                    "({u}, {v}) octave {octave}"
                );
            }
        }
    }

    /// The cast that finds k gives the same bits as `trunc` would: the
    /// exponential with k by `trunc` against the one with k by the cast, on
    /// a dense sweep of the range, around zero (where the two k differ in
    /// the sign of zero) and at random points.
    #[test]
    fn deterministic_exp_gives_the_bits_of_its_trunc_form() {
        fn with_trunc(x: f64) -> f64 {
            if !(-745.0..=709.0).contains(&x) {
                return deterministic_exp(x);
            }
            let k = (x * std::f64::consts::LOG2_E + if x < 0.0 { -0.5 } else { 0.5 }).trunc();
            exp_reduced(x, k)
        }
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let xs = (-1_460_000..=1_420_000)
            .map(|i| i as f64 * 5.1e-4)
            .chain([0.0, -0.0, 1e-300, -1e-300, 0.3465, -0.3466, -744.9, 708.9])
            .chain((0..100_000).map(|_| rng.random_range(-745.0..709.0)));
        for x in xs {
            assert_eq!(
                deterministic_exp(x).to_bits(),
                with_trunc(x).to_bits(),
                "x = {x}"
            );
        }
    }

    #[test]
    fn deterministic_exp_matches_std() {
        for i in -2000..=2000 {
            let x = i as f64 * 0.0173;
            let (a, b) = (deterministic_exp(x), x.exp());
            assert!(((a - b) / b).abs() < 4e-15, "x = {x}: {a} vs {b}");
        }
        assert_eq!(deterministic_exp(0.0), 1.0);
        assert_eq!(deterministic_exp(-800.0), 0.0);
        assert!(deterministic_exp(-740.0) > 0.0);
    }

    #[test]
    fn noise_is_bounded_and_seeded() {
        let mut min: f64 = 1.0;
        let mut max: f64 = -1.0;
        for i in 0..5000 {
            let (u, v) = (i as f64 * 0.137 - 300.0, i as f64 * 0.071 + 12.0);
            let n = fbm(42, u, v);
            assert!((-1.0..=1.0).contains(&n));
            min = min.min(n);
            max = max.max(n);
        }
        assert!(
            min < -0.3 && max > 0.3,
            "noise should use its range: {min} {max}"
        );
        // Lattice values are the noise at lattice points of octave 0 … up
        // to the other octaves; value_noise alone is exact there.
        assert_eq!(value_noise(7, 0, 3.0, -2.0), lattice_value(7, 0, 3, -2));
    }

    #[test]
    fn generation_is_deterministic() {
        let a = rough(11).generate_height_field().unwrap();
        let b = rough(11).generate_height_field().unwrap();
        let c = rough(12).generate_height_field().unwrap();
        assert_eq!(a.heights_m(), b.heights_m());
        assert_ne!(a.heights_m(), c.heights_m());
        assert_eq!((a.ncols(), a.nrows()), (61, 41));
        // Byte-identical golden: a checksum of the bits of every height, so
        // that a change of hash, noise or exp on any platform is caught.
        let checksum = a
            .heights_m()
            .iter()
            .fold(0u64, |acc, h| splitmix64(acc ^ h.to_bits() as u64));
        // Recorded on x86_64 Linux; any platform must reproduce them bit for bit.
        assert_eq!(checksum, 0x0382_da7f_2cf0_5d0a);
        assert_eq!(lattice_value(11, 2, -5, 9), 0.505_088_003_257_163_9);
        assert_eq!(a.node_height_m(17, 23), 529.784_484_863_281_3);
    }

    #[test]
    fn validation_names_the_parameter() {
        let mut r = single_peak();
        r.cell_size_m = 0.0;
        assert!(r
            .generate_height_field()
            .unwrap_err()
            .to_string()
            .contains("cell_size_m"));
        let mut r = single_peak();
        r.peaks[0].radius_m = -1.0;
        assert!(r
            .generate_height_field()
            .unwrap_err()
            .to_string()
            .contains("radius_m"));
        let mut r = single_peak();
        r.noise_amplitude_m = 10.0;
        r.noise_wavelength_m = f64::NAN;
        assert!(r
            .generate_height_field()
            .unwrap_err()
            .to_string()
            .contains("noise_wavelength_m"));
        let mut r = single_peak();
        r.width_m = 1e9;
        r.depth_m = 1e9;
        assert!(matches!(
            r.generate_height_field().unwrap_err(),
            WorldError::GridTooLarge { .. }
        ));
        let mut r = single_peak();
        r.width_m = 50.0;
        assert!(matches!(
            r.generate_height_field().unwrap_err(),
            WorldError::GridTooSmall { .. }
        ));
    }
}
