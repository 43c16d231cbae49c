"""What the engines share: the scenario as fmpy's SSP reader sees it, the running units and the Trace."""

from __future__ import annotations

import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy.fmi2 import fmi2True
from fmpy.ssp.ssd import read_ssd
from lxml import etree

from ..fmu_io import OpenFmu, RealPort

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


# Models whose doStep(t, h) advances their state to t + h and leaves the outputs of that state: after
# doStep(t_k-1, h) they hold their outputs at t_k, before any input of step k is known (the plant; a skill
# streaming its rollout, CartesianDmp's `skill.step(h)`). The other models are sampled laws: doStep(t, h)
# computes the outputs over [t, t + h] from the inputs at t. FMI 2.0's ModelStructure cannot tell the two
# apart (every one of them computes its outputs in fmi2DoStep and declares them independent of the inputs),
# so the lock-step master takes it from the model identifier (a 6-joint build's too).
STATE_MODELS = ("MujocoPlant", "MujocoPlantBimanual", "JointQuintic", "CartesianDmp", "BimanualDmp", "SymmetricProMp")


@dataclass
class Trace:
    t: np.ndarray  # (N+1,) communication points
    values: dict[str, np.ndarray]  # "component.variable" -> (N+1,)
    wall_s: float  # the stepping loop only (not loading and initialization)
    engine: str

    @property
    def steps_per_s(self) -> float:
        return (len(self.t) - 1) / self.wall_s

    def array(self, component: str, base: str, n: int) -> np.ndarray:
        """(N+1, n) of component.base[1..n]."""
        return np.stack([self.values[f"{component}.{base}[{i}]"] for i in range(1, n + 1)], axis=1)


@dataclass
class Scenario:
    """A flat SSP 1.0 system read with fmpy.ssp.ssd (validated against fmpy's SSP 1.0 schemas)."""

    path: Path
    name: str
    step_size: float
    stop_time: float
    components: list[str]
    sources: dict[str, str]  # component -> FMU path inside the .ssp
    parameters: dict[str, list[tuple[str, str, str]]]  # component -> (name, type, value text)
    connections: list[tuple[str, str, str, str]]  # (start element, start connector, end element, end connector)

    @property
    def steps(self) -> int:
        return int(round(self.stop_time / self.step_size))

    @property
    def step_ns(self) -> int:
        """libcosim's step size: integer nanoseconds."""
        return int(round(self.step_size * 1e9))

    def time(self, k: int) -> float:
        """t_k as libcosim passes it to fmi2DoStep (integer nanoseconds, converted to seconds; its step
        size is the difference of two such times, t_{k+1} - t_k)."""
        return k * self.step_ns / 1e9


def read_scenario(path: Path) -> Scenario:
    ssd = read_ssd(str(path))  # validates against fmpy's SystemStructureDescription.xsd (SSP 1.0)
    if ssd.version != "1.0":
        raise ValueError(f"{path}: SSP version {ssd.version!r}, the engines read 1.0")
    with zipfile.ZipFile(path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    exp = root.find("ssd:DefaultExperiment", NS)
    algo = None if exp is None else exp.find(".//osp:FixedStepAlgorithm", NS)
    if algo is None:
        raise ValueError(f"{path}: no DefaultExperiment with an osp:FixedStepAlgorithm annotation")
    comps = [c for c in ssd.system.elements if getattr(c, "source", None)]
    params = {}
    for c in comps:
        params[c.name] = [
            (p.name, p.type, p.value) for b in c.parameterBindings for s in b.parameterValues for p in s.parameters
        ]
    return Scenario(
        path=path,
        name=ssd.name,
        step_size=float(algo.get("baseStepSize")),
        stop_time=float(exp.get("stopTime")),
        components=[c.name for c in comps],
        sources={c.name: c.source for c in comps},
        parameters=params,
        connections=[(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections],
    )


def typed(kind: str, text: str):
    if kind == "Real":
        return float(text)
    if kind == "Integer":
        return int(text)
    if kind == "Boolean":
        if text not in ("true", "false", "1", "0"):
            raise ValueError(f"Boolean value {text!r}")
        return text in ("true", "1")
    if kind == "String":
        return text
    raise ValueError(f"parameter type {kind!r} is not supported")


class Unit:
    """One component's FMU instance (fmpy FMU2Slave) with ports for its connected inputs and outputs and
    for the variables recorded from it."""

    def __init__(self, scenario: Scenario, name: str, unzipped: Path, record: list[str]):
        self.name = name
        self.fmu = OpenFmu(unzipped / scenario.sources[name], instance_name=name)
        md = self.fmu.md
        self.by_name = {v.name: v for v in md.modelVariables}
        self.inputs = RealPort(md, [ec for _, _, ee, ec in scenario.connections if ee == name])
        self.outputs = RealPort(md, list(dict.fromkeys(sc for se, sc, _, _ in scenario.connections if se == name)))
        self.recorded = RealPort(md, record)
        self.state_outputs = md.coSimulation.modelIdentifier.rstrip("0123456789") in STATE_MODELS
        self.parameters = [(n, typed(kind, text)) for n, kind, text in scenario.parameters.get(name, [])]

    def set_parameters(self) -> None:
        """The component's .ssv values, in state Instantiated (start values; an input's initial value)."""
        f = self.fmu.fmu
        for n, v in self.parameters:
            if n not in self.by_name:
                raise KeyError(f"{self.name}: parameter {n!r} is not a variable of the FMU")
            vr = [self.by_name[n].valueReference]
            if isinstance(v, bool):
                f.setBoolean(vr, [v])
            elif isinstance(v, int):
                f.setInteger(vr, [v])
            elif isinstance(v, str):
                f.setString(vr, [v])
            else:
                f.setReal(vr, [v])

    def enter_initialization(self) -> None:
        self.fmu.fmu.setupExperiment(startTime=0.0)
        self.fmu.fmu.enterInitializationMode()

    def exit_initialization(self) -> None:
        self.fmu.fmu.exitInitializationMode()
        self.fmu.initialized = True

    def set_inputs(self) -> None:
        self.inputs.set(self.fmu.fmu)

    def get_outputs(self) -> None:
        self.outputs.get(self.fmu.fmu)

    def record(self) -> np.ndarray:
        return self.recorded.get(self.fmu.fmu)

    def begin_step(self, t: float) -> None:
        """Nothing to do before an FMU's outputs at t_k are read (see plant_python.PythonPlant)."""

    def do_step(self, t: float, h: float) -> None:
        f = self.fmu.fmu
        status = f.fmi2DoStep(f.component, t, h, fmi2True)
        if status > 1:
            raise RuntimeError(f"{self.name}: fmi2DoStep(t = {t}, h = {h}) returned {status}")

    def end(self, ok: bool) -> None:
        if ok:
            self.fmu.close()
        else:
            self.fmu.abort()


@dataclass
class Wiring:
    """Vectorised transfers: per receiving unit, (source unit, source indices, destination indices)."""

    into: dict[str, list[tuple[Unit, np.ndarray, np.ndarray]]] = field(default_factory=dict)

    @classmethod
    def of(cls, scenario: Scenario, units: dict[str, Unit]) -> Wiring:
        w = cls({n: [] for n in units})
        for dst in units.values():
            pairs: dict[str, tuple[list[int], list[int]]] = {}
            for se, sc, ee, ec in scenario.connections:
                if ee == dst.name:
                    s, d = pairs.setdefault(se, ([], []))
                    s.append(units[se].outputs.names.index(sc))
                    d.append(dst.inputs.names.index(ec))
            w.into[dst.name] = [(units[s], np.array(a), np.array(b)) for s, (a, b) in pairs.items()]
        return w

    def transfer(self, dst: Unit) -> None:
        for src, s, d in self.into[dst.name]:
            dst.inputs.values[d] = src.outputs.values[s]


def open_units(scenario: Scenario, record: list[str]) -> tuple[tempfile.TemporaryDirectory, dict[str, Unit]]:
    """Extracts the .ssp and instantiates every component (the caller ends them with close_units)."""
    tmp = tempfile.TemporaryDirectory(prefix=f"ssp_{scenario.name}_")
    with zipfile.ZipFile(scenario.path) as z:
        z.extractall(tmp.name)
    per_unit: dict[str, list[str]] = {n: [] for n in scenario.components}
    for r in record:
        comp, var = r.split(".", 1)
        per_unit[comp].append(var)
    units: dict[str, Unit] = {}
    try:
        for n in scenario.components:
            units[n] = Unit(scenario, n, Path(tmp.name), per_unit[n])
    except BaseException:
        close_units(tmp, units, ok=False)
        raise
    return tmp, units


def close_units(tmp: tempfile.TemporaryDirectory, units: dict, ok: bool) -> None:
    for u in units.values():
        u.end(ok)
    tmp.cleanup()


def initialize(units: list, wiring: Wiring) -> None:
    """libcosim's fixed-step initialization, which every engine here follows: start values in state
    Instantiated, setupExperiment + enterInitializationMode, then as many exchange iterations (set inputs,
    get outputs, transfer) as there are units, exitInitializationMode, get outputs, transfer."""
    for u in units:
        u.set_parameters()
    for u in units:
        u.enter_initialization()
    for _ in range(len(units)):
        for u in units:
            u.set_inputs()
            u.get_outputs()
        for u in units:
            wiring.transfer(u)
    for u in units:
        u.exit_initialization()
        u.get_outputs()
    for u in units:
        wiring.transfer(u)
