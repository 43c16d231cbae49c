"""The validation experiments. Each module follows the protocol of `skillfmu_validation.experiment`
(NAME, run(out_dir, quick) -> Result); REGISTRY is the list `run_all` runs, in this order."""

REGISTRY = (
    "wam_pd",
    "gravity_hold",
    "rig_hold_track",
    "exudyn_vs_mujoco",
    "bench_pinocchio",
    "urdf_crosscheck",
    "urdf_arms",
    "lasa_reproduction",
    "pouring_skill",
    "admittance_ftc_circle",
    "admittance_robustness",
    "admittance_contact",
    "kinesthetic_refinement",
    "peg_in_hole_assembly",
    "symmetric_rl",
    "engines",
)
