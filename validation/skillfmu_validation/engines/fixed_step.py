"""The fmpy engine: a fixed-step master on fmpy's FMI 2.0 API (FMU2Slave) over the SSD as fmpy's own
SSP reader (fmpy.ssp.ssd.read_ssd, the SSP 1.0 schemas) parses it, with libcosim's algorithm
(fixed_step_algorithm.cpp): initialization as common.initialize, then per step every unit sets its
inputs, steps from t_k and reads its outputs, and only then are the values transferred. t_k and h are
libcosim's (Scenario.time).

Why not fmpy 0.3.32's own `fmpy.ssp.simulate.simulate_ssp`: it ignores the SSD's ParameterBindings (values
only through its `parameter_set` argument, and there Real/Integer/Boolean only: the `robot` String
parameter cannot be set), starts every connector at 0.0 and exchanges nothing during initialization, so
AdmittanceFtc's first step sees q = 0 and a zero quaternion reference instead of the plant's q0 and the
skill's start pose: on circle.ssp its fmi2DoStep(t = 0) returns fmi2Error ("reference quaternion is not
unit: quat_ref[1] = 0, …") and simulate_ssp raises. It also accumulates t += h.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from .common import Trace, Wiring, close_units, initialize, open_units, read_scenario


def run(ssp: Path, record: list[str], stop_time: float | None = None) -> Trace:
    sc = read_scenario(ssp)
    steps = sc.steps if stop_time is None else int(round(stop_time / sc.step_size))
    tmp, units = open_units(sc, record)
    ok = False
    try:
        order = list(units.values())
        wiring = Wiring.of(sc, units)
        initialize(order, wiring)
        logs = {u.name: np.empty((steps + 1, u.recorded.n)) for u in order}
        for u in order:
            logs[u.name][0] = u.record()
        wall0 = time.perf_counter()
        for k in range(steps):
            t, h = sc.time(k), sc.time(k + 1) - sc.time(k)
            for u in order:
                u.set_inputs()
                u.do_step(t, h)
                u.get_outputs()
            for u in order:
                wiring.transfer(u)
            for u in order:
                logs[u.name][k + 1] = u.record()
        wall = time.perf_counter() - wall0
        values = {f"{u.name}.{n}": logs[u.name][:, i] for u in order for i, n in enumerate(u.recorded.names)}
        ok = True
    finally:
        close_units(tmp, units, ok)
    return Trace(np.array([sc.time(k) for k in range(steps + 1)]), values, wall, "fmpy")
