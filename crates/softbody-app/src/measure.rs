//! Summaries of repeated measurements.

/// The median, smallest and largest of `v` (not empty).
pub(crate) fn median_and_spread(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let mid = v.len() / 2;
    let median = if v.len() % 2 == 1 {
        v[mid]
    } else {
        0.5 * (v[mid - 1] + v[mid])
    };
    (median, v[0], v[v.len() - 1])
}
