//! The distance-mesh per-step path allocates nothing (docs/methods.md §J): mesh and J_d (§J.1), GMR at
//! the phase (§J.2), weights (§J.3, with and without the manipulability factor), the prioritised IK
//! with its active set (§J.4), over a whole lift including the grasp and the release, on the full mesh
//! and on 20 % of the edges (§J.5).

use controllers::distance_mesh::controller::Settings;
use controllers::distance_mesh::model::ReductionDefault;
use controllers::distance_mesh::synthetic::{box_and_table, lift_demos};
use controllers::distance_mesh::{learn, DistanceMesh, LearnOptions, Reduction, StepInput};
use controllers::robot::Rig;

#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;
use alloc_counter::count as count_allocs;

#[test]
fn distance_mesh_reproduction_does_not_allocate() {
    let robot = |name: &str| match name {
        "wam" => Ok(include_str!("../../robots/wam.json").to_string()),
        _ => Err(format!("no robot {name}")),
    };
    let rig = Rig::from_json(include_str!("../../robots/rig_wam2.json"), "rig_wam2", robot).unwrap();
    let demos = lift_demos(&rig, 3, 40, 5).unwrap();
    let mut o = LearnOptions { grid: 30, ..LearnOptions::default() };
    o.gmm.states = 4;
    let (model, _) = learn(&rig, "rig_wam2", &box_and_table(), &demos, &o, vec![]).unwrap();
    let reduced = Some(ReductionDefault { criterion: Reduction::Spring, fraction: 0.2 });
    for (reduction, manipulability) in [(None, false), (reduced, true)] {
        let settings = Settings { reduction, manipulability, ..Settings::default() };
        let mut c = DistanceMesh::new(model.clone(), rig.clone(), "rig_wam2", settings).unwrap();
        let mut q = demos[0].q[0];
        let objects = [demos[0].objects[0][0]];
        let dt = 5e-3;
        let steps = (model.duration / dt) as usize + 10;
        let (n, held) = count_allocs(|| {
            let mut held = 0;
            for k in 0..steps {
                let out = c.step(&StepInput { t: k as f64 * dt, q: &q, objects: &objects }).unwrap();
                held += usize::from(out.held);
                for i in 0..14 {
                    q[i] += dt * out.qd[i];
                }
            }
            held
        });
        assert!(held > 0, "the grasp must happen inside the counted steps");
        assert_eq!(n, 0, "{} edges: {n} allocations", c.edges());
    }
}
