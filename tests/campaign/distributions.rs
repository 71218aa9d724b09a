//! Statistics of every distribution over 10^4 draws (no scenario flown): sample mean and
//! standard deviation within 4 σ/√N of the specification, bounds, choice frequencies, the
//! rotation angle of quaternion dispersions; draws depend only on (seed, run index).

use cfsr::campaign::Campaign;

/// Draws per statistic.
const N: u64 = 10_000;

/// A campaign over the default scenario with `dispersions` (TOML) and `runs` runs.
fn campaign(seed: u64, runs: u64, dispersions: &str) -> Campaign {
    let text = format!("[campaign]\nscenario = \"default\"\nruns = {runs}\nseed = {seed}\n{dispersions}");
    Campaign::from_toml_str(&text, std::path::Path::new(".")).unwrap()
}

/// Columns of `N` draws: one vector per dispersed column.
fn draws(c: &Campaign) -> Vec<Vec<f64>> {
    let mut cols = vec![Vec::new(); c.dispersed_columns().len()];
    for i in 0..N {
        for (col, x) in cols.iter_mut().zip(c.sample(i)) {
            col.push(x);
        }
    }
    cols
}

/// Sample mean and standard deviation.
fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (m, (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0)).sqrt())
}

/// Checks the sample mean and std of `x` against `mean` and `std` (4 σ/√N; the std of the
/// sample std is about σ/√(2N) for a normal, taken as σ √((κ − 1)/(4N)) with kurtosis κ).
fn check(name: &str, x: &[f64], mean: f64, std: f64, kurtosis: f64) {
    let (m, s) = mean_std(x);
    let n = x.len() as f64;
    assert!((m - mean).abs() < 4.0 * std / n.sqrt(), "{name}: mean {m} vs {mean}");
    let sd_of_sd = std * ((kurtosis - 1.0) / (4.0 * n)).sqrt();
    assert!((s - std).abs() < 4.0 * sd_of_sd, "{name}: std {s} vs {std}");
}

/// The standard normal density.
fn phi(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

#[test]
fn normal_uniform_truncated_and_choice_match_their_specification() {
    let c = campaign(
        3,
        N,
        r#"
[[dispersion]]
key = "target.angular_velocity"
distribution = "normal"
mean = [0.0, -0.01, 0.0035]
std = [0.0005, 0.002, 0.001]
[[dispersion]]
key = "base.start_position"
distribution = "uniform"
low = [0.3, -9.5, 0.1]
high = [0.9, -8.5, 0.7]
[[dispersion]]
key = "propulsion.isp"
distribution = "truncated_normal"
mean = 220.0
std = 20.0
low = 200.0
high = 270.0
[[dispersion]]
key = "gains.task"
distribution = "choice"
values = [0.3, 0.5, 0.9]
"#,
    );
    assert_eq!(
        c.dispersed_columns(),
        [
            "target.angular_velocity[0]",
            "target.angular_velocity[1]",
            "target.angular_velocity[2]",
            "base.start_position[0]",
            "base.start_position[1]",
            "base.start_position[2]",
            "propulsion.isp",
            "gains.task"
        ]
    );
    let d = draws(&c);
    for (k, (m, s)) in [(0.0, 0.0005), (-0.01, 0.002), (0.0035, 0.001)].into_iter().enumerate() {
        check("normal", &d[k], m, s, 3.0);
    }
    for (k, (lo, hi)) in [(0.3, 0.9), (-9.5, -8.5), (0.1, 0.7)].into_iter().enumerate() {
        let x = &d[3 + k];
        assert!(x.iter().all(|v| *v >= lo && *v < hi), "uniform out of [{lo}, {hi})");
        // Uniform: mean (a+b)/2, std (b−a)/√12, kurtosis 9/5.
        check("uniform", x, 0.5 * (lo + hi), (hi - lo) / 12f64.sqrt(), 1.8);
    }
    // Truncated normal: the closed-form mean and variance of N(μ, σ²) on [a, b].
    let (mu, sigma, a, b) = (220.0, 20.0, 200.0, 270.0);
    let (al, be) = ((a - mu) / sigma, (b - mu) / sigma);
    let z = cfsr::campaign::normal_cdf(be) - cfsr::campaign::normal_cdf(al);
    let mean = mu + sigma * (phi(al) - phi(be)) / z;
    let var = sigma * sigma * (1.0 + (al * phi(al) - be * phi(be)) / z - ((phi(al) - phi(be)) / z).powi(2));
    let x = &d[6];
    assert!(x.iter().all(|v| (a..=b).contains(v)), "truncated normal out of bounds");
    let (lo, hi) = x.iter().fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
    assert!(lo < a + 0.5 && hi > b - 5.0, "the draws reach both ends: [{lo}, {hi}]");
    check("truncated normal", x, mean, var.sqrt(), 3.0);
    // Choice: each value with probability 1/3 (binomial σ = √(N p (1 − p))).
    for v in [0.3, 0.5, 0.9] {
        let count = d[7].iter().filter(|x| **x == v).count() as f64;
        let (n, p) = (N as f64, 1.0 / 3.0);
        assert!((count - n * p).abs() < 4.0 * (n * p * (1.0 - p)).sqrt(), "choice {v}: {count}");
    }
    assert!(d[7].iter().all(|x| [0.3, 0.5, 0.9].contains(x)));
}

#[test]
fn quaternion_keys_take_a_small_rotation_of_the_nominal() {
    let std_rad = 0.05;
    let c = campaign(
        5,
        N,
        &format!("[[dispersion]]\nkey = \"base.start_attitude\"\ndistribution = \"normal\"\nstd = {std_rad}\n"),
    );
    let nominal = cfsr::mission::Scenario::default().base.start_attitude;
    let (mut angles, mut axes) = (Vec::new(), [Vec::new(), Vec::new(), Vec::new()]);
    for i in 0..N {
        let q = c.sample(i);
        assert!((q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12, "unit quaternion");
        // δq = q ⊗ q_nominal⁻¹ (xyzw): its angle and axis.
        let [x0, y0, z0, w0] = nominal;
        let (x1, y1, z1, w1) = (q[0], q[1], q[2], q[3]);
        let (xi, yi, zi, wi) = (-x0, -y0, -z0, w0);
        let w = w1 * wi - x1 * xi - y1 * yi - z1 * zi;
        let x = w1 * xi + x1 * wi + y1 * zi - z1 * yi;
        let y = w1 * yi - x1 * zi + y1 * wi + z1 * xi;
        let z = w1 * zi + x1 * yi - y1 * xi + z1 * wi;
        let s = (x * x + y * y + z * z).sqrt();
        let angle = 2.0 * s.atan2(w.abs());
        angles.push(angle);
        if s > 1e-9 {
            let sign = w.signum();
            for (a, v) in axes.iter_mut().zip([x, y, z]) {
                a.push(sign * v / s);
            }
        }
    }
    // |θ| with θ ~ N(0, σ²): E|θ| = σ √(2/π), E θ² = σ².
    let n = N as f64;
    let mean_abs = angles.iter().sum::<f64>() / n;
    let sd_abs = std_rad * (1.0 - 2.0 / std::f64::consts::PI).sqrt();
    assert!((mean_abs - std_rad * (2.0 / std::f64::consts::PI).sqrt()).abs() < 4.0 * sd_abs / n.sqrt(), "{mean_abs}");
    let ms = angles.iter().map(|a| a * a).sum::<f64>() / n;
    assert!((ms - std_rad * std_rad).abs() < 4.0 * std_rad * std_rad * 2f64.sqrt() / n.sqrt(), "{ms}");
    // The axis is uniform on the sphere (the sign of θ folded in): each component has mean 0
    // and variance 1/3.
    for a in &axes {
        check("axis", a, 0.0, (1.0 / 3.0f64).sqrt(), 9.0 / 5.0);
    }
}

#[test]
fn a_run_draws_the_same_values_whatever_the_campaign_size_and_order() {
    let spec = "[[dispersion]]\nkey = \"orbit.altitude\"\ndistribution = \"uniform\"\nlow = 4e5\nhigh = 6e5\n\
                [[dispersion]]\nkey = \"base.start_attitude\"\ndistribution = \"normal\"\nstd = 0.1\n";
    let small = campaign(9, 10, spec);
    let large = campaign(9, 1_000_000, spec);
    let backwards: Vec<Vec<f64>> = (0..10).rev().map(|i| small.sample(i)).collect();
    for i in 0..10u64 {
        let (a, b) = (small.sample(i), large.sample(i));
        assert_eq!(
            a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(a, backwards[9 - i as usize]);
    }
    assert_ne!(small.sample(0), small.sample(1));
    assert_ne!(campaign(10, 10, spec).sample(0), small.sample(0), "another seed draws other values");
}
