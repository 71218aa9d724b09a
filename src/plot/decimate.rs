//! Decimation of long series for drawing: the shape survives because every bucket keeps its
//! lowest and highest point.

/// At most about `max_points` of `points` (x order kept): the first and last point, and in
/// each of `max_points / 2 − 1` equal buckets between them the points of least and greatest
/// y, in their original order. `points` unchanged when it has at most `max_points`.
pub fn decimate(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= max_points.max(4) {
        return points.to_vec();
    }
    let buckets = (max_points.max(4) / 2 - 1).max(1);
    let inner = &points[1..n - 1];
    let size = inner.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    out.push(points[0]);
    for chunk in inner.chunks(size) {
        let lo = (0..chunk.len()).min_by(|&a, &b| chunk[a].1.total_cmp(&chunk[b].1)).unwrap_or(0);
        let hi = (0..chunk.len()).max_by(|&a, &b| chunk[a].1.total_cmp(&chunk[b].1)).unwrap_or(0);
        let (first, second) = (lo.min(hi), lo.max(hi));
        out.push(chunk[first]);
        if second != first {
            out.push(chunk[second]);
        }
    }
    out.push(points[n - 1]);
    out
}

#[cfg(test)]
mod tests {
    use super::decimate;

    /// A spike and a dip in a long flat series survive; the count stays within the bound.
    #[test]
    fn extremes_survive() {
        let mut pts: Vec<(f64, f64)> = (0..100_000).map(|i| (f64::from(i), 0.0)).collect();
        pts[31_337].1 = 5.0;
        pts[77_000].1 = -3.0;
        let d = decimate(&pts, 1000);
        assert!(d.len() <= 1000, "{}", d.len());
        assert!(d.contains(&(31_337.0, 5.0)) && d.contains(&(77_000.0, -3.0)));
        assert_eq!((d[0], d[d.len() - 1]), (pts[0], pts[99_999]));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
        assert_eq!(decimate(&pts[..10], 1000), pts[..10].to_vec());
    }
}
