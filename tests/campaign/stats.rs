//! The success-rate interval: the beta quantile and the Clopper–Pearson bounds against closed
//! forms (k = 0, 1, n − 1, n; I_x(½, ½) = (2/π) asin √x) and published values; quantiles.

use cfsr::campaign::stats::{beta_cdf, beta_quantile, clopper_pearson, quantile_sorted, MetricStats};

#[test]
fn clopper_pearson_matches_closed_forms_and_tables() {
    let alpha = 0.05f64;
    for n in [1u64, 2, 7, 10, 100, 1000, 100_000] {
        let nf = n as f64;
        // k = 0 and k = n: the bounds solve (1 − p)^n = α/2 and p^n = α/2.
        let (lo, hi) = clopper_pearson(0, n, alpha);
        assert_eq!(lo, 0.0);
        assert!((hi - (1.0 - (alpha / 2.0).powf(1.0 / nf))).abs() < 1e-12, "n = {n}: {hi}");
        let (lo, hi) = clopper_pearson(n, n, alpha);
        assert_eq!(hi, 1.0);
        assert!((lo - (alpha / 2.0).powf(1.0 / nf)).abs() < 1e-12, "n = {n}: {lo}");
        if n >= 2 {
            // k = 1: Beta(1, n) has CDF 1 − (1 − x)^n; k = n − 1: Beta(n, 1) has CDF x^n.
            let (lo, _) = clopper_pearson(1, n, alpha);
            assert!((lo - (1.0 - (1.0 - alpha / 2.0).powf(1.0 / nf))).abs() < 1e-12, "n = {n}: {lo}");
            let (_, hi) = clopper_pearson(n - 1, n, alpha);
            assert!((hi - (1.0 - alpha / 2.0).powf(1.0 / nf)).abs() < 1e-12, "n = {n}: {hi}");
        }
    }
    // Published exact intervals (Clopper & Pearson 1934; the tables of binomial confidence
    // limits): 5 of 10 → [0.1871, 0.8129]; 0 of 10 → [0, 0.3085]; 10 of 10 → [0.6915, 1].
    let (lo, hi) = clopper_pearson(5, 10, alpha);
    assert!((lo - 0.187086).abs() < 5e-6 && (hi - 0.812914).abs() < 5e-6, "{lo} {hi}");
    let (_, hi) = clopper_pearson(0, 10, alpha);
    assert!((hi - 0.3085).abs() < 5e-5, "{hi}");
    // The interval is symmetric: k of n ↔ n − k of n.
    let (a, b) = clopper_pearson(37, 250, alpha);
    let (c, d) = clopper_pearson(213, 250, alpha);
    assert!((a - (1.0 - d)).abs() < 1e-12 && (b - (1.0 - c)).abs() < 1e-12);
}

#[test]
fn the_incomplete_beta_and_its_quantile_match_closed_forms() {
    for x in [1e-6f64, 0.01, 0.2, 0.5, 0.77, 0.999] {
        let arcsine = 2.0 / std::f64::consts::PI * x.sqrt().asin();
        assert!((beta_cdf(x, 0.5, 0.5) - arcsine).abs() < 1e-13, "x = {x}");
        // The Beta(2, 3) CDF, ∫ 12 t (1 − t)² dt = 6x² − 8x³ + 3x⁴.
        let poly = 6.0 * x * x - 8.0 * x.powi(3) + 3.0 * x.powi(4);
        assert!((beta_cdf(x, 2.0, 3.0) - poly).abs() < 1e-13, "x = {x}");
        assert!((beta_quantile(beta_cdf(x, 2.0, 3.0), 2.0, 3.0) - x).abs() < 1e-9, "x = {x}");
    }
}

#[test]
fn quantiles_interpolate_between_order_statistics() {
    let v: Vec<f64> = (1..=101).map(f64::from).collect();
    assert_eq!(quantile_sorted(&v, 0.5), 51.0);
    assert_eq!(quantile_sorted(&v, 0.95), 96.0);
    assert!((quantile_sorted(&[1.0, 2.0, 4.0], 0.75) - 3.0).abs() < 1e-15);
    let s = MetricStats::of(&[3.0, f64::NAN, 1.0, 2.0]);
    assert_eq!((s.count, s.min, s.mean, s.p50, s.max), (3, 1.0, 2.0, 2.0, 3.0));
}
