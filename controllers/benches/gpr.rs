//! GPR forcing term (docs/methods.md §B): learning on 4 × 1000 samples (issue 4 target ≤ 1 s) and
//! evaluation of the posterior mean with a 500-point support set for 1 and 7 dimensions (a
//! CartesianDmp step: 3 position + 3 orientation + stiffness; the DMP step with GPR must stay ≤ 20 µs),
//! plus the posterior variance (O(M²), offline/diagnostic).

use controllers::dmp::forcing::{Forcing, ForcingData};
use controllers::dmp::gpr::{GprForcing, GprOptions};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::time::Duration;

/// 4 aligned demonstrations × 1000 samples (common phases, as after dmp::align) of `dims` dimensions.
fn data(dims: usize) -> ForcingData {
    let mut state = 0x9e3779b97f4a7c15u64;
    let mut noise = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let ax = -(0.01f64).ln();
    let mut d = ForcingData { phase: vec![], target: vec![vec![]; dims] };
    for demo in 0..4 {
        for k in 0..1000 {
            let x = (-ax * k as f64 / 999.0).exp();
            d.phase.push(x);
            for (j, t) in d.target.iter_mut().enumerate() {
                t.push(50.0 * (6.0 * x + j as f64).sin() * (1.0 + j as f64) + demo as f64 + 2.0 * noise());
            }
        }
    }
    d
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("gpr");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for dims in [1usize, 7] {
        let d = data(dims);
        g.bench_function(format!("fit_4x1000_{dims}d"), |b| {
            b.iter(|| GprForcing::fit(black_box(&d), &GprOptions::default()).unwrap())
        });
    }
    g.finish();

    let mut g = c.benchmark_group("gpr_eval");
    for dims in [1usize, 7] {
        let model = GprForcing::fit(&data(dims), &GprOptions::default()).unwrap();
        assert_eq!(model.support_len(), 500);
        let mut out = vec![0.0; dims];
        let mut x = 0.0;
        g.bench_function(format!("eval_500pts_{dims}d"), |b| {
            b.iter(|| {
                x = if x > 1.0 { 0.005 } else { x + 0.001 };
                model.eval(black_box(x), &mut out);
                black_box(out[0])
            })
        });
        let mut scratch = model.scratch();
        g.bench_function(format!("variance_500pts_{dims}d"), |b| {
            b.iter(|| {
                x = if x > 1.0 { 0.005 } else { x + 0.001 };
                model.variance(black_box(x), &mut scratch, &mut out);
                black_box(out[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
