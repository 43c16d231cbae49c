//! One distance-mesh control step (docs/methods.md §J): mesh and J_d of two 7-joint WAMs with a box
//! and a table (26 points, §J.1), GMR of every kept edge at the phase (§J.2), weights (§J.3), the
//! prioritised IK with closure, joint-limit and clearance rows (§J.4) — on the full mesh and on 20 %
//! of the edges (§J.5 springs). Issue 16's targets: ≤ 100 µs full, ≤ 30 µs reduced. The model is
//! learned here from the synthetic lift demonstrations (4 demos, K = 10 states, 100-sample grid);
//! the step runs closed loop (perfect tracking) through the whole motion, grasp and release included.
//! Wall time and this thread's CPU time are both measured (the shared machine's load inflates wall time).

use controllers::distance_mesh::controller::Settings;
use controllers::distance_mesh::model::ReductionDefault;
use controllers::distance_mesh::synthetic::{box_and_table, lift_demos};
use controllers::distance_mesh::{learn, DistanceMesh, LearnOptions, Reduction, StepInput};
use controllers::robot::Rig;
use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

/// This thread's CPU time (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`): the machine the benchmarks run on
/// is shared, and wall time there counts the other processes' share too. Both are reported.
struct ThreadCpu;

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

extern "C" {
    fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
}

const CLOCK_THREAD_CPUTIME_ID: i32 = 3;

fn thread_cpu() -> Duration {
    let mut t = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `t` is a valid, writable timespec; the clock id is Linux's thread CPU clock.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

impl Measurement for ThreadCpu {
    type Intermediate = Duration;
    type Value = Duration;
    fn start(&self) -> Duration {
        thread_cpu()
    }
    fn end(&self, i: Duration) -> Duration {
        thread_cpu() - i
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        static WALL: WallTime = WallTime;
        WALL.formatter()
    }
}

fn bench<M: Measurement + 'static>(c: &mut Criterion<M>, clock: &str) {
    let robot = |name: &str| match name {
        "wam" => Ok(include_str!("../robots/wam.json").to_string()),
        _ => Err(format!("no robot {name}")),
    };
    let rig = Rig::from_json(include_str!("../robots/rig_wam2.json"), "rig_wam2", robot).unwrap();
    let demos = lift_demos(&rig, 4, 100, 3).unwrap();
    let (model, _) = learn(&rig, "rig_wam2", &box_and_table(), &demos, &LearnOptions::default(), vec![]).unwrap();
    let reduced = Some(ReductionDefault { criterion: Reduction::Spring, fraction: 0.2 });
    for (name, reduction) in [("full", None), ("20pct", reduced)] {
        let settings = Settings { reduction, ..Settings::default() };
        let mut ctl = DistanceMesh::new(model.clone(), rig.clone(), "rig_wam2", settings).unwrap();
        let edges = ctl.edges();
        let dt = 5e-3;
        let steps = (model.duration / dt) as usize;
        let (q0, objects) = (demos[0].q[0], [demos[0].objects[0][0]]);
        let mut q = q0;
        let mut k = 0usize;
        c.bench_function(&format!("DistanceMesh/rig_wam2/{name}_{edges}_edges/step/{clock}"), |b| {
            b.iter(|| {
                if k == steps {
                    (k, q) = (0, q0);
                    ctl.reset();
                }
                let out = ctl.step(&StepInput { t: k as f64 * dt, q: &q, objects: &objects }).unwrap();
                for i in 0..14 {
                    q[i] += dt * out.qd[i];
                }
                k += 1;
                out.cost
            })
        });
    }
}

fn wall(c: &mut Criterion) {
    bench(c, "wall");
}

fn cpu(c: &mut Criterion<ThreadCpu>) {
    bench(c, "thread_cpu");
}

criterion_group!(wall_time, wall);
criterion_group! {
    name = cpu_time;
    config = Criterion::default().with_measurement(ThreadCpu);
    targets = cpu
}
criterion_main!(wall_time, cpu_time);
