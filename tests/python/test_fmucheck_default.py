"""The FMU Compliance Checker's default co-simulation run (`fmuCheck <model.fmu>`, no options), reproduced in
fmpy for every packaged FMU: the checker itself is not on PyPI, crates.io, Debian or npm (pip download
fmuchecker / FMUComplianceChecker: no distribution; apt-cache search fmu, npm view fmuchecker: nothing).

What the default run does, from modelica-tools/FMUComplianceChecker at 862ac16:
- include/fmuChecker.h: DEFAULT_MAX_OUTPUT_PTS = 500; src/Common/fmuChecker.c init_fmu_check_data:
  maxOutputPts = 500, stopTime = 0, no step size set, log level info; prepare_time_step_info: without -s the
  stop time is DefaultExperiment's stopTime, and without -h / -n the step is h = stopTime / 500.
  DefaultExperiment's stepSize is NOT used (1 s stop time: h = 2 ms; 5 s: 10 ms; 6 s: 12 ms).
- src/FMI2/fmi2_cs_sim.c fmi2_cs_simulate: fmi2Instantiate("Test FMI 2.0 CS", visible = false, loggingOn =
  true: FMIL's fmi2_import_instantiate passes log_level > nothing, the resources of the unzipped FMU) ->
  (no input file: fmi2_set_inputs sets nothing, so the inputs keep their start values) ->
  fmi2SetupExperiment(toleranceDefined = false, DefaultExperiment's tolerance, tstart = DefaultExperiment's
  startTime, stopTimeDefined = false) -> fmi2EnterInitializationMode -> fmi2ExitInitializationMode ->
  the output row at tstart -> while tcur < tend: tnext = tcur + h; if tnext > tend − 1e-3·h and
  canHandleVariableCommunicationStepSize: h = tend − tcur, tnext = tend (the last step lands on tend,
  with the round-off of the accumulated tcur); fmi2DoStep(tcur, h, newStep = true); tcur = tnext; the
  output row -> fmi2Terminate -> fmi2FreeInstance. A status other than OK/Warning ends the loop with a
  fatal error ("Simulation loop terminated at time ...").
- src/FMI2/fmi2_check.c fmi2_write_csv_data: an output row (when time >= the next output time
  stopTime·k/500) calls fmi2GetReal/Integer/Boolean/String on every model variable, one at a time; a
  status other than OK is a warning. fmi2_checker_logger: an FMU message with a non-OK status counts as an
  FMU-reported problem; an instance name other than the one given, or a component environment not passed
  back, is an error. src/Common/fmuChecker.c: allocateMemory/freeMemory not balanced at the end is an error.

With stop times 1, 5 and 6 s that is 500 steps of 2, 10 and 12 ms, the last one 0.0019999999999992246,
0.01000000000006196 and 0.012000000000068844 s (every FMU here declares canHandleVariableCommunicationStepSize):
the FMUs with a control period must accept a whole multiple of it up to that round-off.
The test follows that sequence and asserts stricter than 0 errors: every call returns fmi2OK, tcur reaches
the stop time, no FMU log message with a non-OK status, the instance name and component environment come
back, allocateMemory/freeMemory balance.
"""

from __future__ import annotations

import ctypes
import shutil
from ctypes import c_void_p

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2Boolean,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Integer,
    fmi2Real,
    fmi2String,
    fmi2ValueReference,
)

INSTANCE = "Test FMI 2.0 CS"
MAX_OUTPUT_PTS = 500
STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
_libc = ctypes.CDLL(None)
_libc.calloc.restype = c_void_p
_libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
_libc.free.argtypes = [c_void_p]


class Checker:
    """The checker's callbacks: log messages, the instance name and environment, allocate/free balance."""

    ENV = 0x5EED  # the component environment handed to fmi2Instantiate, compared in every logger call

    def __init__(self):
        self.messages: list[str] = []
        self.errors: list[str] = []
        self.blocks = 0
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self.logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(self.allocate)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(self.free)
        self.callbacks.componentEnvironment = c_void_p(self.ENV)

    def logger(self, env, instance, status, category, message):
        if env != self.ENV:
            self.errors.append("FMU logger callback does not propagate component environment to the application")
        name = instance.decode() if instance else None
        if name != INSTANCE:
            self.errors.append(f"FMU does not utilize provided instance name ({INSTANCE} != {name})")
        if status != 0:
            text = message.decode(errors="replace") if message else ""
            self.messages.append(f"[{STATUS[status] if status < len(STATUS) else status}] {text}")

    def allocate(self, n, size):
        p = _libc.calloc(n, size)
        if p:
            self.blocks += 1
        return p

    def free(self, p):
        if p:
            self.blocks -= 1
            _libc.free(p)


def read_all(fmu: FMU2Slave, variables, fails: list[str], t: float) -> None:
    """fmi2_write_csv_data: every variable, one get call each."""
    for v in variables:
        vr = (fmi2ValueReference * 1)(v.valueReference)
        buf, get = {
            "Real": ((fmi2Real * 1)(), fmu.fmi2GetReal),
            "Integer": ((fmi2Integer * 1)(), fmu.fmi2GetInteger),
            "Enumeration": ((fmi2Integer * 1)(), fmu.fmi2GetInteger),
            "Boolean": ((fmi2Boolean * 1)(), fmu.fmi2GetBoolean),
            "String": ((fmi2String * 1)(), fmu.fmi2GetString),
        }[v.type]
        status = get(fmu.component, vr, 1, buf)
        if status != 0:
            fails.append(f"fmiGetXXX returned status: {STATUS[status]} for variable {v.name} at t = {t!r}")


def default_run(path) -> dict:
    md = read_model_description(str(path))
    de = md.defaultExperiment
    tstart = float(de.startTime) if de and de.startTime is not None else 0.0
    tend = float(de.stopTime) if de and de.stopTime is not None else 1.0  # FMIL's default stop time
    tol = float(de.tolerance) if de and de.tolerance is not None else 1e-4  # FMIL's default tolerance
    h = tend / MAX_OUTPUT_PTS
    var_step = bool(md.coSimulation.canHandleVariableCommunicationStepSize)
    checker = Checker()
    fails: list[str] = []
    unzip = extract(str(path))
    fmu = FMU2Slave(
        guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=INSTANCE
    )
    fmu.instantiate(visible=False, callbacks=checker.callbacks, loggingOn=True)
    assert fmu.component, f"{path.name}: fmi2Instantiate returned NULL"
    tcur, steps, next_out, out_step = tstart, 0, 0.0, 0

    def output(t: float) -> None:
        nonlocal next_out, out_step
        if t < next_out:
            return
        out_step += 1
        next_out = min(tend * out_step / MAX_OUTPUT_PTS, tend)
        read_all(fmu, md.modelVariables, fails, t)

    try:
        for name, call in (
            ("fmi2SetupExperiment", lambda: fmu.fmi2SetupExperiment(fmu.component, 0, tol, tstart, 0, 0.0)),
            ("fmi2EnterInitializationMode", lambda: fmu.fmi2EnterInitializationMode(fmu.component)),
            ("fmi2ExitInitializationMode", lambda: fmu.fmi2ExitInitializationMode(fmu.component)),
        ):
            status = call()
            if status != 0:
                fails.append(f"{name} returned {STATUS[status]}")
        output(tstart)
        while tcur < tend:
            tnext = tcur + h
            if tnext > tend - 1e-3 * h:
                if var_step:
                    h = tend - tcur
                    tnext = tend
                else:
                    fails.append("FMU does not support variable communication stepsize.")
            status = fmu.fmi2DoStep(fmu.component, tcur, h, 1)
            if status != 0:
                fails.append(f"fmi2DoStep({tcur!r}, {h!r}) returned {STATUS[status]}")
            tcur = tnext
            steps += 1
            output(tcur)
        status = fmu.fmi2Terminate(fmu.component)
        if status != 0:
            fails.append(f"fmi2Terminate returned {STATUS[status]}")
    except FMICallException as e:
        fails.append(f"Simulation loop terminated at time {tcur!r}: {e}")
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)
    if checker.blocks:
        fails.append(
            f"Memory leak: freeMemory was not called for {checker.blocks} block(s) allocated by allocateMemory"
        )
    return {
        "tcur": tcur,
        "tend": tend,
        "h": tend / MAX_OUTPUT_PTS,
        "steps": steps,
        "fails": fails + checker.errors,
        "messages": checker.messages,
    }


def test_fmucheck_default_run(fmu_path):
    r = default_run(fmu_path)
    problems = r["fails"] + [f"FMU reported {m}" for m in r["messages"]]
    assert not problems, f"{fmu_path.name} (h = {r['h']!r}, stop {r['tend']!r}): " + "; ".join(problems[:5])
    assert r["tcur"] == r["tend"], f"{fmu_path.name}: the run ended at {r['tcur']!r}, not at {r['tend']!r}"
    assert r["steps"] == pytest.approx(MAX_OUTPUT_PTS, abs=1), f"{fmu_path.name}: {r['steps']} steps"
