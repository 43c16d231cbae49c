"""Opening an .fmu with fmpy's low-level API and looking up value references by name.

Value references always come from the .fmu's own modelDescription.xml, never from constants here,
so a renumbered variable table cannot silently connect the wrong signal.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2Real, fmi2ValueReference


class RealPort:
    """A fixed list of Real variables with pre-allocated ctypes buffers and a numpy view on them,
    so the per-step cost is one memcpy plus one FMI call (no list -> ctypes conversion per step)."""

    def __init__(self, md, names: list[str]):
        by_name = {v.name: v for v in md.modelVariables}
        missing = [n for n in names if n not in by_name]
        if missing:
            raise KeyError(f"{md.modelName}: no variables named {missing}")
        for n in names:
            if by_name[n].type != "Real":
                raise TypeError(f"{md.modelName}: {n} is {by_name[n].type}, expected Real")
        self.names = list(names)
        self.n = len(names)
        self.vr = (fmi2ValueReference * self.n)(*[by_name[n].valueReference for n in names])
        self.buf = (fmi2Real * self.n)()
        self.values = np.frombuffer(self.buf, dtype=np.float64)

    def set(self, fmu: FMU2Slave) -> None:
        fmu.fmi2SetReal(fmu.component, self.vr, self.n, self.buf)

    def get(self, fmu: FMU2Slave) -> np.ndarray:
        """Returns a view on the buffer: copy it if it must survive the next get()."""
        fmu.fmi2GetReal(fmu.component, self.vr, self.n, self.buf)
        return self.values


def indexed(base: str, n: int) -> list[str]:
    return [f"{base}[{i}]" for i in range(1, n + 1)]


class OpenFmu:
    """An extracted .fmu and one instantiated FMU2Slave, used as a context manager:

        with OpenFmu(path, "name") as fmu:
            fmu.initialize(0.0, None, params)
            ... doStep ...

    Leaving the block normally ends the instance with fmi2Terminate + fmi2FreeInstance (close());
    leaving it by an exception only frees it (abort()): after a failed call the FMU is in its Error
    state, where fmi2Terminate is not allowed (FMI 2.0 state table). A failed initialize() frees the
    instance itself, so a factory may return an initialized OpenFmu for the caller's `with`."""

    def __init__(self, path: str | Path, instance_name: str = "instance", logging: bool = False):
        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(f"{self.path} does not exist (build it with `cargo xtask fmus`)")
        self.md = read_model_description(str(self.path))
        self.dir = extract(str(self.path))
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        # fmpy's default callbacks print the FMU's log messages.
        self.fmu.instantiate(loggingOn=logging)
        self.initialized = False
        self.freed = False

    def __enter__(self) -> OpenFmu:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()

    def port(self, names: list[str]) -> RealPort:
        return RealPort(self.md, names)

    def initialize(self, start_time: float, stop_time: float | None, parameters: dict[str, float | str]) -> None:
        """Set parameters/start values (state Instantiated) -> setupExperiment ->
        enter/exitInitializationMode. String values go to String variables (e.g. `robot`).
        On failure the instance is freed and the exception propagates."""
        try:
            reals = {k: v for k, v in parameters.items() if not isinstance(v, str)}
            texts = {k: v for k, v in parameters.items() if isinstance(v, str)}
            if reals:
                p = self.port(list(reals))
                p.values[:] = list(reals.values())
                p.set(self.fmu)
            if texts:
                by_name = {v.name: v for v in self.md.modelVariables}
                self.fmu.setString([by_name[k].valueReference for k in texts], list(texts.values()))
            self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
            self.fmu.enterInitializationMode()
            self.fmu.exitInitializationMode()
        except BaseException:
            self.abort()
            raise
        self.initialized = True

    def close(self) -> None:
        """Normal end: fmi2Terminate (errors propagate), then free."""
        try:
            if self.initialized and not self.freed:
                self.fmu.terminate()
        finally:
            self.abort()

    def abort(self) -> None:
        """End after a failed call: only fmi2FreeInstance (see the class docstring). Idempotent."""
        if self.freed:
            return
        self.freed = True
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)
