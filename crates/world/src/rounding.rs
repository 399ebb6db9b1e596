//! Rounding without a library call: the baseline x86-64 instruction set has
//! no `floor`, so `f64::floor` is a call; the hot loops (the shadow query's
//! ray coordinates, the synthetic terrain's noise) truncate instead.

/// `x.floor()` by truncation: the same value for every `x` but for the sign
/// of a zero result (`−0.0` gives `0.0`, which no comparison sees). Values of
/// magnitude 2⁵² and more are integers, and infinities and NaN are their own
/// floor: they are returned as they are, so the cast never saturates.
#[inline(always)]
pub(crate) fn floor_by_cast(x: f64) -> f64 {
    // Not below 2⁵² in magnitude, or NaN: already its own floor.
    if x.abs() >= 4_503_599_627_370_496.0 || x.is_nan() {
        return x;
    }
    let truncated = x as i64 as f64;
    if truncated > x {
        truncated - 1.0
    } else {
        truncated
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// `floor_by_cast` is `floor` on random values of every magnitude,
    /// integers, halves and values next to them, both signs, the largest
    /// finite values and the non-finite ones; bit for bit but for the sign
    /// of a zero.
    #[test]
    fn floor_by_cast_equals_floor() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(43);
        let mut values: Vec<f64> = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.5,
            2f64.powi(52),
            -2f64.powi(52),
            2f64.powi(52).next_down(),
            -2f64.powi(53),
            9.3e18,
            -9.3e18,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for _ in 0..100_000 {
            let x = rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-3..22));
            values.extend([x, x.round(), x.round().next_up(), x.round().next_down()]);
        }
        for x in values {
            let (got, want) = (floor_by_cast(x), x.floor());
            assert!(
                got.to_bits() == want.to_bits() || (got == 0.0 && want == 0.0),
                "floor of {x}: {got} against {want}"
            );
        }
        assert!(floor_by_cast(f64::NAN).is_nan());
    }
}
