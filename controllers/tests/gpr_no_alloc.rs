//! `GprForcing::eval` (and `variance` with its scratch) must not allocate: they run in the real-time
//! step of an FMU (docs/methods.md §B.4, dmp/forcing.rs). Own counting allocator (an integration test
//! is its own binary), armed per thread so concurrently running tests do not count.

use controllers::dmp::forcing::{Forcing, ForcingData};
use controllers::dmp::gpr::{GprForcing, GprOptions};

// The counting allocator shared by every no-allocation test (alloc-counter/).
#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;
use alloc_counter::count as count_allocs;

#[test]
fn eval_and_variance_do_not_allocate() {
    let (n, _) = count_allocs(|| vec![1u8; 3]);
    assert!(n >= 1, "the counting allocator does not count");
    // 7 dimensions (a Cartesian skill: 3 position, 3 orientation, stiffness), 4 × 1000 samples.
    let mut data = ForcingData { phase: vec![], target: vec![vec![]; 7] };
    for demo in 0..4 {
        for k in 0..1000 {
            let x = (-(4.6 * k as f64 / 999.0)).exp();
            data.phase.push(x);
            for d in 0..7 {
                data.target[d].push((5.0 * x + d as f64).sin() * (1.0 + d as f64) + 0.01 * demo as f64);
            }
        }
    }
    for dims in [1usize, 7] {
        let data = ForcingData { phase: data.phase.clone(), target: data.target[..dims].to_vec() };
        let g = GprForcing::fit(&data, &GprOptions::default()).unwrap();
        assert_eq!(g.support_len(), 500);
        let mut out = vec![0.0; dims];
        let mut scratch = g.scratch();
        let (n, sum) = count_allocs(|| {
            let mut sum = 0.0;
            for k in 0..2000 {
                let x = 1.2 * k as f64 / 1999.0;
                g.eval(x, &mut out);
                sum += out[0];
                g.variance(x, &mut scratch, &mut out);
                sum += out[0];
            }
            sum
        });
        assert!(sum.is_finite());
        assert_eq!(n, 0, "{n} allocations in 2000 eval + variance calls ({dims} dims)");
    }
}
