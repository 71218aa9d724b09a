//! `cargo bench --bench dynamics`: ABA, CRBA and RNEA on example-robot-data's ur5 and panda
//! and on the built-in default servicer (free-flyer root, zero gravity), and an ABA
//! chain-length sweep n = 1..30. Each iteration cycles through 1000 precomputed random
//! states, as benches/pinocchio/bench.cpp does for Pinocchio. Compare with
//! `python3 benches/compare.py` after `benches/pinocchio/run.sh`.
use std::hint::black_box;
use std::path::Path;

use cfsr::core::{
    config::random_configuration,
    dynamics::{aba, crba, rnea, RootMotion},
    spatial::Se3,
    Body, Data, Joint, JointKind, JointLimits, Model, Name,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{Matrix3, Vector3};

const STATES: usize = 1000;

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    x: Vec<f64>,
}

fn states(model: &Model) -> Vec<State> {
    let mut seed = 0x5eed_u64;
    let mut normal = move || {
        // Box–Muller on a SplitMix64 stream.
        let mut u = || {
            seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = seed;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (((z ^ (z >> 31)) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    (0..STATES)
        .map(|k| {
            let mut q = vec![0.0; model.nq()];
            random_configuration(model, k as u64, &mut q).unwrap();
            State { q, v: (0..model.nv()).map(|_| normal()).collect(), x: (0..model.nv()).map(|_| normal()).collect() }
        })
        .collect()
}

/// The sweep chain of benches/pinocchio/bench.cpp: a 100 kg free-flyer base and n revolute
/// joints about z, y, x, z, ... spaced 0.3 m along x, 2 kg links.
fn chain(n: usize) -> Model {
    let name = Name::new("b").unwrap();
    let base =
        Body::new(&name, 100.0, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 14.0))).unwrap();
    let mut model = Model::new("chain", "base", base).unwrap();
    let link_inertia = Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.015, 0.0005, 0.0, 0.0005, 0.01);
    let mut parent = 0;
    for k in 1..=n {
        let axis = match k % 3 {
            1 => Vector3::z(),
            2 => Vector3::y(),
            _ => Vector3::x(),
        };
        let joint = Joint {
            kind: JointKind::Revolute,
            parent,
            placement: Se3::new(Matrix3::identity(), Vector3::new(0.3, 0.0, 0.0)),
            axis,
            limits: JointLimits::UNBOUNDED,
            damping: 0.0,
        };
        let body = Body::new(&name, 2.0, Vector3::new(0.15, 0.0, 0.0), link_inertia).unwrap();
        parent = model.add_joint(&format!("j{k}"), joint, &format!("l{k}"), body).unwrap();
    }
    model
}

fn robots(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/urdf");
    let urdf = |file: &str| cfsr::urdf::load_file(&dir.join(file)).unwrap();
    let models = [
        ("ur5", urdf("ur5_robot.urdf")),
        ("panda", urdf("panda.urdf")),
        ("servicer", cfsr::core::robots::default_servicer().unwrap()),
    ];
    for (id, model) in models {
        let states = states(&model);
        let mut data = Box::new(Data::new());
        let root = RootMotion::INERTIAL;
        let mut i = 0;
        c.bench_function(&format!("aba/{id}"), |b| {
            b.iter(|| {
                let s = &states[i % STATES];
                i += 1;
                black_box(aba(&model, &mut data, &s.q, &s.v, &s.x, &root, None).unwrap()[0])
            })
        });
        c.bench_function(&format!("crba/{id}"), |b| {
            b.iter(|| {
                let s = &states[i % STATES];
                i += 1;
                black_box(crba(&model, &mut data, &s.q).unwrap()[(0, 0)])
            })
        });
        c.bench_function(&format!("rnea/{id}"), |b| {
            b.iter(|| {
                let s = &states[i % STATES];
                i += 1;
                black_box(rnea(&model, &mut data, &s.q, &s.v, &s.x, &root, None).unwrap()[0])
            })
        });
    }
}

fn chain_sweep(c: &mut Criterion) {
    let mut group = c.benchmark_group("aba_chain");
    for n in 1..=30 {
        let model = chain(n);
        let states = states(&model);
        let mut data = Box::new(Data::new());
        let mut i = 0;
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                let s = &states[i % STATES];
                i += 1;
                black_box(aba(&model, &mut data, &s.q, &s.v, &s.x, &RootMotion::INERTIAL, None).unwrap()[0])
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_millis(800));
    targets = robots, chain_sweep
}
criterion_main!(benches);
