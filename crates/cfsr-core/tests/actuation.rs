//! The actuation stage (docs/actuators.md): thrust allocation against the Clarabel QP solver
//! on random layouts, pulse-width modulation bounds and impulse tracking, the propellant
//! formula, a thruster pair's Δv against `F t / m`, and the errors naming their key.

use cfsr_core::{
    actuation::{
        allocate, check_reachable, propellant_kg, rk4_pulsed_period, rocket_equation_propellant_kg, AxisMask,
        PulseModulator, Thruster, ThrusterLayout, G0_MPS2, MAX_THRUSTERS,
    },
    Body, Data, Error, Model, Name,
};
use clarabel::{algebra::CscMatrix, solver::*};
use nalgebra::{Matrix3, Vector3};

/// SplitMix64: reproducible uniform numbers in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    fn unit(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0));
            if v.norm() > 0.1 && v.norm() < 1.0 {
                return v.normalize();
            }
        }
    }
}

/// The 12-thruster layout of a 2 m cube: a pair of opposed thrusters on each face's edge
/// centres, able to produce every force and moment.
fn cube_layout(max_thrust_n: f64) -> ThrusterLayout {
    let mut thrusters = Vec::new();
    for axis in 0..3 {
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        for sign in [1.0, -1.0] {
            for offset in [1.0, -1.0] {
                let mut p = Vector3::zeros();
                p[a] = offset;
                p[b] = 0.0;
                let mut d = Vector3::zeros();
                d[axis] = sign;
                p[axis] = -sign;
                thrusters.push(Thruster::new(p, d, max_thrust_n, 0.02, 220.0));
            }
        }
    }
    ThrusterLayout::new(&thrusters).unwrap()
}

/// The reference: `min ½ uᵀ H u + gᵀ u` on the box by Clarabel, with the same `H`, `g` as the
/// module docs define (`H = Bᵀ S B + ε I`): its solution, and the lower bound its dual gives
/// on the objective `½ ‖S (B u − w)‖² + ½ ε ‖u‖²`.
fn clarabel_allocation(layout: &ThrusterLayout, w: &[f64; 6], axes: AxisMask) -> (Vec<f64>, f64) {
    let ts = layout.thrusters();
    let n = ts.len();
    let b: Vec<[f64; 6]> = ts.iter().map(|t| t.nominal_wrench_per_newton_b()).collect();
    let sel = |k: usize| if axes.0[k] { 1.0 } else { 0.0 };
    let mut h = vec![vec![0.0; n]; n];
    let mut largest = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            h[i][j] = (0..6).map(|k| sel(k) * b[i][k] * b[j][k]).sum();
        }
        largest = largest.max(h[i][i]);
    }
    let eps = cfsr_core::actuation::allocation::REGULARIZATION * largest;
    let mut upper_tri = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in i..n {
            upper_tri[i][j] = h[i][j] + if i == j { eps } else { 0.0 };
        }
    }
    let g: Vec<f64> = (0..n).map(|i| -(0..6).map(|k| sel(k) * b[i][k] * w[k]).sum::<f64>()).collect();
    let p = CscMatrix::from(&upper_tri);
    let mut a_rows = vec![vec![0.0; n]; 2 * n];
    let mut rhs = vec![0.0; 2 * n];
    for (j, t) in ts.iter().enumerate() {
        a_rows[j][j] = 1.0;
        rhs[j] = t.max_thrust_n;
        a_rows[n + j][j] = -1.0;
    }
    let a = CscMatrix::from(&a_rows);
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-9)
        .tol_gap_rel(1e-9)
        .tol_feas(1e-9)
        .tol_ktratio(1e-7)
        .max_iter(500)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &g, &a, &rhs, &[NonnegativeConeT(2 * n)], settings).unwrap();
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    let constant = 0.5 * (0..6).map(|k| sel(k) * w[k] * w[k]).sum::<f64>();
    (solver.solution.x.clone(), solver.solution.obj_val_dual + constant)
}

/// `ε = REGULARIZATION · max_j ‖S B_j‖²` of the module docs.
fn epsilon(layout: &ThrusterLayout, axes: AxisMask) -> f64 {
    let largest = layout
        .thrusters()
        .iter()
        .map(|t| {
            let c = t.nominal_wrench_per_newton_b();
            (0..6).filter(|&k| axes.0[k]).map(|k| c[k] * c[k]).sum::<f64>()
        })
        .fold(0.0, f64::max);
    cfsr_core::actuation::allocation::REGULARIZATION * largest
}

/// `½ ‖S (B u − w)‖² + ½ ε ‖u‖²`.
fn objective(layout: &ThrusterLayout, w: &[f64; 6], axes: AxisMask, u: &[f64]) -> f64 {
    let ts = layout.thrusters();
    let eps = epsilon(layout, axes);
    let mut r = [0.0; 6];
    for (t, &x) in ts.iter().zip(u) {
        let c = t.nominal_wrench_per_newton_b();
        for k in 0..6 {
            r[k] += c[k] * x;
        }
    }
    let fit: f64 = (0..6).filter(|&k| axes.0[k]).map(|k| (r[k] - w[k]).powi(2)).sum();
    0.5 * fit + 0.5 * eps * u.iter().map(|x| x * x).sum::<f64>()
}

#[test]
fn allocation_matches_clarabel_on_1000_random_layouts_within_bounds() {
    // Both solve a strongly convex problem (modulus μ = ε): ours must reach Clarabel's
    // objective, and both lie within √(2 (f − f_dual) / μ) of the optimum, with f_dual
    // Clarabel's dual bound; so they agree to the sum of those radii.
    let mut rng = Rng(7);
    let (mut worst_gap, mut worst_objective, mut close) = (0.0f64, 0.0f64, 0usize);
    for case in 0..1000 {
        let n = 4 + (rng.next() * (MAX_THRUSTERS - 3) as f64) as usize;
        let thrusters: Vec<Thruster> = (0..n)
            .map(|_| {
                let p = Vector3::new(rng.range(-1.5, 1.5), rng.range(-1.5, 1.5), rng.range(-1.5, 1.5));
                Thruster::new(p, rng.unit(), rng.range(1.0, 25.0), 0.0, 220.0)
            })
            .collect();
        let layout = ThrusterLayout::new(&thrusters).unwrap();
        // Wrenches from well inside to far outside what the layout can give.
        let scale = rng.range(0.1, 60.0);
        let w: [f64; 6] = core::array::from_fn(|_| rng.range(-scale, scale));
        let axes = [AxisMask::ALL, AxisMask::FORCE, AxisMask::MOMENT][case % 3];
        let ours = allocate(&layout, &w, axes).unwrap();
        assert!(ours.converged, "case {case}: {} iterations", ours.iterations);
        for (j, t) in layout.thrusters().iter().enumerate() {
            let u = ours.thrust_n[j];
            assert!((0.0..=t.max_thrust_n).contains(&u), "case {case}: thrust {j} = {u}");
        }
        let (reference, dual) = clarabel_allocation(&layout, &w, axes);
        let f = |x: &[f64]| objective(&layout, &w, axes, x);
        let (f_ours, f_ref) = (f(&ours.thrust_n[..n]), f(&reference));
        let tolerance = 1e-10 * (1.0 + f_ref.abs());
        assert!(f_ours <= f_ref + tolerance, "case {case}: objective {f_ours} vs Clarabel {f_ref}");
        assert!(f_ours >= dual - tolerance, "case {case}: objective {f_ours} below the dual bound {dual}");
        worst_objective = worst_objective.max((f_ours - f_ref) / (1.0 + f_ref.abs()));
        let mu = epsilon(&layout, axes);
        let radius = |fx: f64| (2.0 * (fx - dual).max(0.0) / mu).sqrt();
        let distance = (0..n).map(|j| (ours.thrust_n[j] - reference[j]).powi(2)).sum::<f64>().sqrt();
        assert!(distance <= radius(f_ours) + radius(f_ref) + 1e-9, "case {case}: |u − u_ref| = {distance}");
        let largest = layout.thrusters().iter().map(|t| t.max_thrust_n).fold(0.0, f64::max);
        worst_gap = worst_gap.max(distance / largest);
        close += usize::from(distance / largest < 1e-6);
        // KKT on the box, from the objective's gradient by central differences: zero where a
        // thrust is free, pushing outward where it sits on a bound.
        for (j, t) in layout.thrusters().iter().enumerate() {
            let h = 1e-6 * t.max_thrust_n;
            let mut x = ours.thrust_n[..n].to_vec();
            x[j] += h;
            let up = f(&x);
            x[j] -= 2.0 * h;
            let down = f(&x);
            let gradient = (up - down) / (2.0 * h);
            let scale = 1e-6 * (1.0 + w.iter().map(|a| a.abs()).fold(0.0, f64::max)) * largest;
            let u = ours.thrust_n[j];
            let ok = if u <= 0.0 {
                gradient >= -scale
            } else if u >= t.max_thrust_n {
                gradient <= scale
            } else {
                gradient.abs() <= scale
            };
            assert!(ok, "case {case}: thrust {j} = {u} with gradient {gradient}");
        }
    }
    eprintln!(
        "1000 layouts: objective above Clarabel's at most {worst_objective:.1e} (relative); \
         |u − u_clarabel| / max_thrust below 1e-6 in {close}, at most {worst_gap:.1e}"
    );
}

#[test]
fn a_reachable_wrench_is_met_and_an_unreachable_one_gets_the_bounded_best_fit() {
    let layout = cube_layout(10.0);
    check_reachable(&layout, AxisMask::ALL).unwrap();
    let w = [3.0, -2.0, 1.0, 0.5, -1.5, 2.0];
    let a = allocate(&layout, &w, AxisMask::ALL).unwrap();
    for k in 0..6 {
        assert!((a.wrench_b[k] - w[k]).abs() < 1e-4, "{:?} vs {w:?}", a.wrench_b);
    }
    // Least thrust among exact fits: +x from the two +x thrusters only, 1.5 N each.
    let a = allocate(&layout, &[3.0, 0.0, 0.0, 0.0, 0.0, 0.0], AxisMask::ALL).unwrap();
    let firing: Vec<usize> = (0..12).filter(|&j| a.thrust_n[j] > 1e-9).collect();
    assert_eq!(firing, vec![0, 1], "{:?}", &a.thrust_n[..12]);
    assert!((a.thrust_n[0] - 1.5).abs() < 1e-5 && (a.thrust_n[1] - 1.5).abs() < 1e-5);
    // 50 N along +x is out of reach: both +x thrusters at 10 N, the best bounded fit.
    let a = allocate(&layout, &[50.0, 0.0, 0.0, 0.0, 0.0, 0.0], AxisMask::ALL).unwrap();
    assert!((a.thrust_n[0] - 10.0).abs() < 1e-12 && (a.thrust_n[1] - 10.0).abs() < 1e-12);
    assert!((a.wrench_b[0] - 20.0).abs() < 1e-9);
    // One thruster along +x cannot pull: −1 N gives no thrust.
    let one = ThrusterLayout::new(&[Thruster::new(Vector3::zeros(), Vector3::x(), 2.0, 0.0, 220.0)]).unwrap();
    assert_eq!(allocate(&one, &[-1.0, 0.0, 0.0, 0.0, 0.0, 0.0], AxisMask::FORCE).unwrap().thrust_n[0], 0.0);
    assert_eq!(check_reachable(&one, AxisMask::FORCE), Err(Error::UnreachableAxis { axis: 0 }));
}

#[test]
fn a_force_only_layout_translates_but_cannot_turn() {
    // Six thrusters through the base origin: every force, no moment.
    let ts: Vec<Thruster> = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()]
        .iter()
        .map(|d| Thruster::new(Vector3::zeros(), *d, 5.0, 0.0, 220.0))
        .collect();
    let layout = ThrusterLayout::new(&ts).unwrap();
    check_reachable(&layout, AxisMask::FORCE).unwrap();
    assert_eq!(check_reachable(&layout, AxisMask::ALL), Err(Error::UnreachableAxis { axis: 3 }));
}

#[test]
fn on_times_are_zero_or_within_min_on_time_and_the_period_and_the_impulse_is_tracked() {
    let layout = cube_layout(10.0);
    let dt = 0.1;
    let mut modulator = PulseModulator::new(&layout, dt).unwrap();
    let mut rng = Rng(3);
    let (mut asked, mut given) = ([0.0; 12], [0.0; 12]);
    for _ in 0..5000 {
        let thrust: Vec<f64> =
            (0..12).map(|_| if rng.next() < 0.3 { rng.range(0.0, 10.0) } else { rng.range(0.0, 1.0) }).collect();
        let train = modulator.modulate(&layout, &thrust).unwrap();
        for j in 0..12 {
            let on = train.on_time_s[j];
            assert!(on == 0.0 || (0.02..=dt).contains(&on), "on-time {on}");
            asked[j] += thrust[j] * dt;
            given[j] += on * 10.0;
        }
    }
    // Sigma-delta: the delivered impulse equals the commanded minus what is still carried,
    // which stays below one minimum impulse bit (10 N × 0.02 s).
    for j in 0..12 {
        let carry = modulator.carry_ns()[j];
        assert!((0.0..0.2 + 1e-12).contains(&carry), "carry {carry}");
        assert!((asked[j] - given[j] - carry).abs() < 1e-9 * asked[j], "{} {} {carry}", asked[j], given[j]);
    }
}

#[test]
fn propellant_is_the_sum_of_thrust_times_on_time_over_isp_g0() {
    let layout = cube_layout(4.0);
    let mut modulator = PulseModulator::new(&layout, 0.5).unwrap();
    let thrust = [4.0, 2.0, 0.5, 0.0, 1.0, 3.0, 0.1, 0.0, 4.0, 2.5, 0.3, 1.2];
    let train = modulator.modulate(&layout, &thrust).unwrap();
    let by_hand: f64 = (0..12).map(|j| 4.0 * train.on_time_s[j] / (220.0 * 9.80665)).sum();
    assert_eq!(G0_MPS2, 9.80665);
    assert!((train.propellant_kg(&layout) - by_hand).abs() <= 1e-15 * by_hand);
    assert!(train.firings() == 9, "{:?}", &train.on_time_s[..12]);
    // The rocket equation of the constant-mass Δv = I / m is below I / (Isp g0) by Δv / (2 Isp g0).
    let (mass, impulse, isp) = (550.0, 500.0, 220.0);
    let linear = propellant_kg(impulse, isp);
    let rocket = rocket_equation_propellant_kg(mass, isp, impulse / mass);
    let gap = (linear - rocket) / linear;
    assert!((gap - impulse / mass / (2.0 * isp * G0_MPS2)).abs() < 1e-3 * gap, "{gap}");
}

#[test]
fn a_thruster_pair_gives_the_base_f_t_over_m_and_no_rotation() {
    // A free cube of 300 kg; two +x thrusters at ±0.8 m in y (no net moment), 2 N each, firing
    // 0.37 s of a 0.5 s period, then coasting: Δv = 2 F t_on / m exactly (constant force).
    let base = Body::new(&Name::new("base").unwrap(), 300.0, Vector3::zeros(), Matrix3::identity() * 50.0).unwrap();
    let model = Model::new("cube", "base", base).unwrap();
    let pair = [
        Thruster::new(Vector3::new(0.0, 0.8, 0.0), Vector3::x(), 2.0, 0.01, 220.0),
        Thruster::new(Vector3::new(0.0, -0.8, 0.0), Vector3::x(), 2.0, 0.01, 220.0),
    ];
    let layout = ThrusterLayout::new(&pair).unwrap();
    let dt = 0.5;
    let mut modulator = PulseModulator::new(&layout, dt).unwrap();
    let train = modulator.modulate(&layout, &[2.0 * 0.37 / dt, 2.0 * 0.37 / dt]).unwrap();
    assert!((train.on_time_s[0] - 0.37).abs() < 1e-15);
    let mut data = Box::new(Data::new());
    let (q, v) = ([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], [0.0; 6]);
    let (mut q1, mut v1) = ([0.0; 7], [0.0; 6]);
    let zero = |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
        tau.fill(0.0);
        Ok(())
    };
    rk4_pulsed_period(&model, &mut data, None, (&layout, &train), 0.0, (&q, &v), zero, (&mut q1, &mut v1)).unwrap();
    let dv = 2.0 * 2.0 * 0.37 / 300.0;
    assert!((v1[0] - dv).abs() < 1e-15, "{} vs {dv}", v1[0]);
    // x(dt) = ½ a t_on² + a t_on (dt − t_on).
    let a = 4.0 / 300.0;
    let x = 0.5 * a * 0.37 * 0.37 + a * 0.37 * (dt - 0.37);
    assert!((q1[0] - x).abs() < 1e-15, "{} vs {x}", q1[0]);
    assert!(v1[3..].iter().all(|w| w.abs() < 1e-15) && v1[1].abs() < 1e-15);
    // Averaging the force over the period would put the base at ½ (2F t_on / m / dt) dt²: wrong by
    // a t_on (dt − t_on) / 2.
    let averaged = 0.5 * (4.0 * 0.37 / dt / 300.0) * dt * dt;
    assert!((averaged - x).abs() > 1e-4);
}

#[test]
fn bad_thrusters_get_an_error_naming_the_key() {
    let ok = Thruster::new(Vector3::new(1.0, 0.0, 0.0), Vector3::x(), 5.0, 0.02, 220.0);
    let cases: [(Thruster, &str); 9] = [
        (Thruster { direction_b: Vector3::zeros(), ..ok }, "direction"),
        (Thruster { direction_b: Vector3::new(1.0, 1.0, 0.0), ..ok }, "direction"),
        (Thruster { direction_b: Vector3::new(f64::NAN, 0.0, 0.0), ..ok }, "direction"),
        (Thruster { position_b_m: Vector3::new(0.0, f64::INFINITY, 0.0), ..ok }, "position"),
        (Thruster { max_thrust_n: -1.0, ..ok }, "max_thrust"),
        (Thruster { min_on_time_s: -0.01, ..ok }, "min_on_time"),
        (Thruster { isp_s: 0.0, ..ok }, "isp"),
        (Thruster { magnitude_error: -1.0, ..ok }, "magnitude_error"),
        (Thruster { misalignment_b_rad: Vector3::new(2.0, 0.0, 0.0), ..ok }, "misalignment"),
    ];
    for (bad, key) in cases {
        match ThrusterLayout::new(&[ok, bad]) {
            Err(Error::InvalidThruster { index: 1, key: k, .. }) => assert_eq!(k, key),
            other => panic!("{key}: {other:?}"),
        }
    }
    let layout = ThrusterLayout::new(&[ok]).unwrap();
    let e = PulseModulator::new(&layout, 0.01).unwrap_err();
    assert!(matches!(e, Error::InvalidThruster { index: 0, key: "min_on_time", .. }), "{e:?}");
    assert!(e.to_string().contains("`min_on_time`"), "{e}");
    assert!(ThrusterLayout::new(&[ok; MAX_THRUSTERS + 1]).is_err());
    assert!(allocate(&layout, &[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0], AxisMask::ALL).is_err());
    let mut m = PulseModulator::new(&layout, 0.1).unwrap();
    assert!(m.modulate(&layout, &[6.0]).is_err() && m.modulate(&layout, &[-0.1]).is_err());
}
