"""The libcosim engine: DNV's libcosim through libcosimpy (pinned in requirements.txt), its own SSP loader
(`CosimExecution.from_ssp_file`: the .ssp, the ParameterBindings' .ssv files, the step size of the OSP
annotation) and its fixed-step algorithm; the recorded variables through a time-series observer.

libcosim ends the whole process (not an exception) when an FMU returns fmi2Error during initialization.
"""

from __future__ import annotations

import time
from ctypes import POINTER, c_double, c_int, c_int64, c_size_t, c_uint32
from pathlib import Path

import numpy as np
from libcosimpy._internal import libcosimc, wrap_function
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

from .common import Trace, read_scenario


def _real_samples(obs: CosimObserver, idx: int, vr: int, n: int) -> tuple[np.ndarray, np.ndarray, int]:
    """(time points [ns], values, count) of steps 0..n-1 of one time series. libcosimpy 0.0.6's
    time_series_real_samples trims its result by the number of step numbers equal to 0, which drops one
    sample whenever step 0 (the state after initialization) is among them: the C call directly."""
    get = wrap_function(
        lib=libcosimc(),
        funcname="cosim_observer_slave_get_real_samples",
        argtypes=[POINTER(CosimObserver), c_int, c_uint32, c_int64, c_size_t]
        + [c_double * n, c_int64 * n, c_int64 * n],
        restype=c_int64,
    )
    values, steps, times = (c_double * n)(), (c_int64 * n)(), (c_int64 * n)()
    count = get(obs.ptr(), idx, vr, 0, n, values, steps, times)
    return np.array(times[:]), np.array(values[:]), int(count)


def run(ssp: Path, record: list[str], stop_time: float | None = None) -> Trace:
    sc = read_scenario(ssp)  # the same file: only for the step count
    steps = sc.steps if stop_time is None else int(round(stop_time / sc.step_size))
    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(ssp))
    index = {}

    def ref(name: str) -> tuple[int, int]:
        comp, var = name.split(".", 1)
        if comp not in index:
            index[comp] = ex.slave_index_from_instance_name(comp)
            if index[comp] is None:
                raise KeyError(f"{ssp}: libcosim has no component {comp!r}")
            index[(comp, "vars")] = {v.name.decode(): v.reference for v in ex.slave_variables(index[comp])}
        vr = index[(comp, "vars")].get(var)
        if vr is None:
            raise KeyError(f"{ssp}: component {comp!r} has no variable {var!r}")
        return index[comp], vr

    refs = [ref(r) for r in record]
    obs = CosimObserver.create_time_series(buffer_size=steps + 2)
    ex.add_observer(obs)
    for idx, vr in refs:
        if not obs.start_time_series(idx, vr, CosimVariableType.REAL):
            raise RuntimeError(f"libcosim: cannot observe slave {idx} variable {vr}")
    wall0 = time.perf_counter()
    if not ex.simulate_until(steps * sc.step_ns):
        raise RuntimeError(f"libcosim: simulation of {ssp} failed (status {ex.status()})")
    wall = time.perf_counter() - wall0
    values = {}
    t = None
    for r, (idx, vr) in zip(record, refs):
        times, samples, count = _real_samples(obs, idx, vr, steps + 1)
        if count != steps + 1:
            raise RuntimeError(f"libcosim: {count} samples of {r}, expected {steps + 1}")
        values[r] = samples
        t = times / 1e9
    return Trace(t, values, wall, "libcosim")
