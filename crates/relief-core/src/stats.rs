//! Statistics that are total: defined for any input, NaN and infinities included.
//!
//! A float image can hold NaN anywhere, and sorting puts NaN at one end: a percentile read by
//! index from a filtered, possibly empty list is an out-of-bounds panic waiting to happen.
//! These functions take the finite values only and say `None` when there are none.

/// The `q`-quantile (`q` in [0, 1], clamped) of the finite values: the value at index
/// `⌊n·q⌋` (capped at `n − 1`) of the sorted list. `None` when no value is finite.
pub fn quantile(values: impl IntoIterator<Item = f32>, q: f32) -> Option<f32> {
    let mut v: Vec<f32> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    let q = if q.is_nan() { 0.5 } else { q.clamp(0.0, 1.0) };
    // The factor keeps an `f32` q such as 0.95 (0.94999995…) from losing a whole index.
    let i = ((v.len() as f64 * q as f64 * (1.0 + 1e-6)) as usize).min(v.len() - 1);
    let (_, x, _) = v.select_nth_unstable_by(i, f32::total_cmp);
    Some(*x)
}

/// The median of the finite values ([`quantile`] at 0.5).
pub fn median(values: impl IntoIterator<Item = f32>) -> Option<f32> {
    quantile(values, 0.5)
}

/// The mean of the finite values, summed in `f64` so that large values cannot overflow;
/// `None` when no value is finite.
pub fn mean(values: impl IntoIterator<Item = f32>) -> Option<f32> {
    let (sum, n) = values
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((0f64, 0u64), |(s, n), x| (s + x as f64, n + 1));
    (n > 0).then(|| (sum / n as f64) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_skip_non_finite_values() {
        assert_eq!(median([3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(
            median([f32::NAN, 1.0, f32::NAN, f32::INFINITY, 5.0]),
            Some(5.0)
        );
        assert_eq!(quantile([f32::NAN; 10], 0.95), None);
        assert_eq!(median(std::iter::empty()), None);
        assert_eq!(quantile((0..100).map(|i| i as f32), 0.95), Some(95.0));
        assert_eq!(quantile([1.0, 2.0], 1.0), Some(2.0));
        assert_eq!(quantile([1.0, 2.0], f32::NAN), Some(2.0));
        assert_eq!(mean([1.0, f32::NAN, 3.0, f32::NEG_INFINITY]), Some(2.0));
        assert_eq!(mean([f32::MAX, f32::MAX]), Some(f32::MAX));
        assert_eq!(mean([f32::NAN]), None);
    }
}
