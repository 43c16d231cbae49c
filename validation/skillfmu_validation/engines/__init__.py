"""Three co-simulation engines that run the same SSP 1.0 package (`cargo xtask ssp` writes them to
target/ssp/<scenario>.ssp) and return the same Trace:

- `libcosim`: DNV's libcosim (libcosimpy), its SSP loader and fixed-step algorithm;
- `fixed_step`: a fixed-step master on fmpy's FMI 2.0 API over the SSD as fmpy's own SSP reader parses
  it (fmpy 0.3's simulate_ssp cannot run these systems: see fixed_step.py), the same algorithm as
  libcosim's;
- `lockstep`: a zero-delay Gauss–Seidel master over the same SSD, in the order of validation/cosim.py
  (plant outputs at t_k -> controllers step at t_k -> the plant steps with their torque), with the plant
  either the package's FMU or validation's Python MuJoCo plant.

A fixed-step engine steps every unit from t_k and only then moves values along the connections: every
connection carries one communication step. From a state unit (the plant, a skill FMU: common.STATE_MODELS)
that costs nothing, its outputs after doStep(t_k-1, h) are those at t_k; from a sampled controller it is
one step of delay: the plant applies over [t_k, t_k+1] the torque computed from the state at t_k-1 (the
lock-step master: from the state at t_k). Row k of a Trace holds the values when the plant starts its
step from t_k: the plant's outputs at t_k, the controllers' outputs it applies over [t_k, t_k+1].
"""

from .common import Trace

__all__ = ["Trace"]
