"""The lock-step (Gauss–Seidel, zero-delay) master over an SSD: validation/cosim.py's ordering
(mj_step1 -> FMUs -> mj_step2) for any flat system. Per communication step k:

    the state units (common.STATE_MODELS: the plant, a skill FMU such as CartesianDmp; their
    doStep(t_k-1, h) left their outputs at t_k) give their outputs at t_k;
    every other unit, in the connections' dependency order: inputs <- the current outputs, doStep(t_k, h),
    outputs (direct feed-through: the torque a controller computes from the state at t_k);
    the state units: inputs <- those outputs, doStep(t_k, h) (the torque held over [t_k, t_k+1]).

Initialization is libcosim's (common.initialize), so the three engines start from the same state.
`python_plant`: replace the plant FMU by validation's MuJoCo model stepped as cosim.lockstep steps it
(mj_step1 before the controllers, mj_step2 after): the existing Python experiments' master.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from .common import Trace, Unit, Wiring, close_units, initialize, open_units, read_scenario


def order(units: dict[str, Unit], wiring: Wiring) -> tuple[list[Unit], list[Unit]]:
    """(controllers in dependency order, state units). A cycle among the controllers has no zero-delay
    order."""
    plants = [u for u in units.values() if u.state_outputs]
    rest = [u for u in units.values() if not u.state_outputs]
    done = {u.name for u in plants}
    ordered: list[Unit] = []
    while rest:
        ready = [u for u in rest if all(src.name in done for src, _, _ in wiring.into[u.name])]
        if not ready:
            raise ValueError(f"an algebraic loop among {[u.name for u in rest]}: no zero-delay order")
        for u in ready:
            ordered.append(u)
            done.add(u.name)
            rest.remove(u)
    return ordered, plants


def step(u, wiring: Wiring, t: float, h: float) -> None:
    """Inputs <- the current outputs of the units feeding u, and u steps from t_k."""
    wiring.transfer(u)
    u.set_inputs()
    u.do_step(t, h)


def run(ssp: Path, record: list[str], stop_time: float | None = None, python_plant=None) -> Trace:
    """python_plant: None, or (component name, factory(unit) -> a unit with the same methods, see
    plant_python.PythonPlant) that takes that plant FMU's place."""
    sc = read_scenario(ssp)
    steps = sc.steps if stop_time is None else int(round(stop_time / sc.step_size))
    tmp, fmu_units = open_units(sc, record)
    ok = False
    try:
        units = dict(fmu_units)
        wiring = Wiring.of(sc, units)
        ctrl, plants = order(units, wiring)
        if python_plant is not None:
            name, factory = python_plant
            i = [p.name for p in plants].index(name)  # a unit with state outputs only
            plants[i] = units[name] = factory(units[name])
            wiring = Wiring.of(sc, units)
        initialize(ctrl + plants, wiring)
        logs = {u.name: np.empty((steps + 1, u.recorded.n)) for u in units.values()}
        wall0 = time.perf_counter()
        for k in range(steps):
            t, h = sc.time(k), sc.time(k + 1) - sc.time(k)
            for p in plants:
                p.begin_step(t)
                p.get_outputs()
                logs[p.name][k] = p.record()
            for u in ctrl:
                step(u, wiring, t, h)
                u.get_outputs()
                logs[u.name][k] = u.record()
            for p in plants:
                step(p, wiring, t, h)
        wall = time.perf_counter() - wall0
        for p in plants:
            p.begin_step(sc.time(steps))
            logs[p.name][steps] = p.record()
        for u in ctrl:  # not stepped at t_N: the last outputs are held (as the Python experiments log them)
            logs[u.name][steps] = logs[u.name][steps - 1]
        values = {f"{u.name}.{n}": logs[u.name][:, i] for u in units.values() for i, n in enumerate(u.recorded.names)}
        ok = True
    finally:
        close_units(tmp, fmu_units, ok)
    return Trace(np.array([sc.time(k) for k in range(steps + 1)]), values, wall, "lockstep")
