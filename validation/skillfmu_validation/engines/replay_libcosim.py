"""One FMU alone in libcosim (libcosimpy, pinned in requirements.txt): parameters as initial values, inputs
per step through an override manipulator, outputs after every step through a last-value observer. The
regression replay of tests/regression/<Model>/<case>/ in libcosim (tests/python/test_third_party.py).

libcosim's time is integer nanoseconds and its fixed-step algorithm steps every slave with one step size:
`fixed_grid` says whether a sequence of communication points is such a grid, or why not.
The FMU gets t_k and h as doubles converted from nanoseconds (h as t_{k+1} − t_k), so they can differ from
the ones an importer computes in seconds by the round-off of the step size.
libcosim ends the whole process (not an exception) when an FMU returns fmi2Error during initialization:
`replay_isolated` runs `replay` in a child process, so such an FMU fails the one call, not the caller.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from ctypes import POINTER, c_int64
from pathlib import Path

import numpy as np
from libcosimpy._internal import libcosimc, wrap_function
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NS = 1_000_000_000


def fixed_grid(t: np.ndarray) -> tuple[int, int] | str:
    """(start, step) in ns when the communication points t [s] are start + k·step with integer ns,
    else the reason libcosim cannot step them."""
    ns = np.asarray(t, dtype=float) * NS
    whole = np.round(ns)
    if np.abs(ns - whole).max() > 1e-3:  # 1e-3 ns: far below a step, far above the CSV's decimal round-off
        return f"the communication points are not whole nanoseconds (worst {np.abs(ns - whole).max():.3g} ns off)"
    steps = np.unique(np.diff(whole.astype(np.int64)))
    if len(steps) != 1:
        return f"the step size varies ({', '.join(f'{s / 1e6:g}' for s in steps)} ms): libcosim's fixed-step algorithm has one"
    return int(whole[0]), int(steps[0])


def _execution(start_ns: int, step_ns: int) -> CosimExecution:
    """CosimExecution.from_step_size always starts at t = 0: the C constructor with the start time."""
    create = wrap_function(
        lib=libcosimc(),
        funcname="cosim_execution_create",
        argtypes=[c_int64, c_int64],
        restype=POINTER(CosimExecution),
    )
    ptr = create(start_ns, step_ns)
    if not ptr:
        raise RuntimeError(f"libcosim: cannot create an execution (start {start_ns} ns, step {step_ns} ns)")
    return CosimExecution(CosimExecution._CosimExecution__create_key, ptr)


class _Slave:
    """The value references and types of one slave's variables, by name."""

    def __init__(self, ex: CosimExecution, idx: int, fmu: Path):
        self.idx = idx
        self.fmu = fmu
        self.var = {v.name.decode(): (v.reference, CosimVariableType(v.type)) for v in ex.slave_variables(idx)}

    def split(self, names: list[str]) -> dict[CosimVariableType, tuple[list[int], list[int]]]:
        """{type: (column indices, value references)} of the names."""
        missing = [n for n in names if n not in self.var]
        if missing:
            raise KeyError(f"{self.fmu.name}: no variables named {missing}")
        out: dict[CosimVariableType, tuple[list[int], list[int]]] = {}
        for i, n in enumerate(names):
            vr, ty = self.var[n]
            cols, vrs = out.setdefault(ty, ([], []))
            cols.append(i)
            vrs.append(vr)
        if CosimVariableType.STRING in out:
            bad = [names[i] for i in out[CosimVariableType.STRING][0]]
            raise TypeError(f"{self.fmu.name}: String variables {bad} cannot be a column of numbers")
        return out


def replay(
    fmu: Path,
    start_ns: int,
    step_ns: int,
    params: dict[str, float | str],
    in_names: list[str],
    inputs: np.ndarray,
    out_names: list[str],
) -> tuple[np.ndarray, np.ndarray]:
    """Steps the FMU len(inputs) times from start_ns by step_ns: row k of `inputs` (columns in_names) is set
    before step k, the outputs (out_names) are read after it. Returns (times after each step [ns], outputs).
    Integer and Boolean variables are numbers in `inputs`, `params` and the result (Booleans 0/1)."""
    log_output_level(CosimLogLevel.ERROR)
    ex = _execution(start_ns, step_ns)
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name=fmu.stem))
    if idx < 0:
        raise RuntimeError(f"libcosim: cannot load {fmu}")
    slave = _Slave(ex, idx, fmu)

    initial = {
        CosimVariableType.REAL: lambda vr, x: ex.real_initial_value(idx, vr, float(x)),
        CosimVariableType.INTEGER: lambda vr, x: ex.integer_initial_value(idx, vr, round(float(x))),
        CosimVariableType.BOOLEAN: lambda vr, x: ex.boolean_initial_value(idx, vr, float(x) != 0),
        CosimVariableType.STRING: lambda vr, x: ex.string_initial_value(idx, vr, str(x)),
    }
    # Parameters, then the first row's inputs: libcosim sets initial values in initialization mode.
    first = dict(params) | dict(zip(in_names, inputs[0])) if len(inputs) else dict(params)
    for name, value in first.items():
        if name not in slave.var:
            raise KeyError(f"{fmu.name}: no variable named {name!r}")
        vr, ty = slave.var[name]
        if not initial[ty](vr, value):
            raise RuntimeError(f"libcosim: cannot set the initial value {name} = {value!r} of {fmu.name}")

    manip = CosimManipulator.create_override()
    obs = CosimObserver.create_last_value()
    if not (ex.add_manipulator(manip) and ex.add_observer(obs)):
        raise RuntimeError("libcosim: cannot add the override manipulator and the observer")
    override = {
        CosimVariableType.REAL: lambda vrs, xs: manip.slave_real_values(idx, vrs, [float(x) for x in xs]),
        CosimVariableType.INTEGER: lambda vrs, xs: manip.slave_integer_values(idx, vrs, [round(float(x)) for x in xs]),
        CosimVariableType.BOOLEAN: lambda vrs, xs: manip.slave_boolean_values(idx, vrs, [bool(x != 0) for x in xs]),
    }
    read = {
        CosimVariableType.REAL: lambda vrs: obs.last_real_values(idx, vrs),
        CosimVariableType.INTEGER: lambda vrs: obs.last_integer_values(idx, vrs),
        CosimVariableType.BOOLEAN: lambda vrs: obs.last_boolean_values(idx, vrs),
    }
    ins, outs = slave.split(in_names), slave.split(out_names)
    got = np.empty((len(inputs), len(out_names)))
    times = np.empty(len(inputs), dtype=np.int64)
    for k, row in enumerate(inputs):
        for ty, (cols, vrs) in ins.items():
            if not override[ty](vrs, row[cols]):
                raise RuntimeError(f"libcosim: cannot override the inputs of {fmu.name} at step {k}")
        if not ex.step():
            raise RuntimeError(f"libcosim: step {k} of {fmu.name} failed (status {ex.status()})")
        for ty, (cols, vrs) in outs.items():
            got[k, cols] = np.asarray(read[ty](vrs), dtype=float)
        times[k] = ex.status().current_time
    return times, got


_pool: ProcessPoolExecutor | None = None


def replay_isolated(fmu: Path, *args) -> tuple[np.ndarray, np.ndarray]:
    """`replay(fmu, *args)` in one long-lived child process (a forkserver's: no libcosim or FMU state
    inherited). When libcosim ends that process the call raises and the next call starts a new one.
    multiprocessing's rule holds: the calling script is a file whose top level is `__main__`-guarded."""
    global _pool
    if _pool is None:
        _pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("forkserver"))
    try:
        return _pool.submit(replay, fmu, *args).result()
    except BrokenProcessPool:
        _pool = None
        raise RuntimeError(
            f"libcosim ended its process while replaying {fmu.name} (it does on an fmi2Error during "
            "initialization; the FMU's message is in the log above)"
        ) from None
