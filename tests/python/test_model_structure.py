"""Every packaged FMU's ModelStructure against its behaviour (issue 14 item 2).

An output declared without dependencies on inputs (`dependencies=""`: computed in fmi2DoStep from the
inputs at the step's start) must not change when an input is set before the next step; a direct
feed-through output may change only with the inputs it lists, and every listed input moves some output
(PdBaseline: tau[i] at least with q[i], qd[i], q_ref[i], qd_ref[i], tau_ff[i]). Each Real input in turn is perturbed after one step and every Real output read back.
"""

from __future__ import annotations

import numpy as np
from fmpy import read_model_description
from skillfmu_validation.fmu_io import OpenFmu


def declared(md) -> dict[str, set[str] | None]:
    """output name -> the input names it depends on (None: the attribute is absent = every input)."""
    variables = md.modelVariables
    out = {}
    for u in md.outputs:
        deps = u.dependencies
        names = None if deps is None else {d.name for d in deps}
        out[u.variable.name] = names
    assert set(out) == {v.name for v in variables if v.causality == "output"}
    return out


def perturbed(v) -> float:
    """A value near the start, inside the variable's range."""
    x = float(v.start or 0.0)
    step = 1e-2 * max(1.0, abs(x))
    hi = float(v.max) if v.max is not None else np.inf
    return x + step if x + step <= hi else x - step


def test_outputs_change_only_with_the_inputs_they_declare(fmu_path):
    md = read_model_description(str(fmu_path))
    deps = declared(md)
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    outputs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    h = md.defaultExperiment.stepSize if md.defaultExperiment and md.defaultExperiment.stepSize else 1e-3
    observed: dict[str, set[str]] = {o.name: set() for o in outputs}
    with OpenFmu(fmu_path, "structure") as f:
        f.initialize(0.0, None, {})
        f.fmu.doStep(0.0, float(h))
        out_vr = [o.valueReference for o in outputs]
        base = np.array(f.fmu.getReal(out_vr))
        for v in inputs:
            f.fmu.setReal([v.valueReference], [perturbed(v)])
            moved = np.array(f.fmu.getReal(out_vr)) != base
            f.fmu.setReal([v.valueReference], [float(v.start or 0.0)])
            assert np.array_equal(np.array(f.fmu.getReal(out_vr)), base), f"{v.name} restored"
            for o, m in zip(outputs, moved):
                if m:
                    observed[o.name].add(v.name)
    for o in outputs:
        listed = deps[o.name]
        assert listed is not None, f"{fmu_path.stem}: {o.name} declares no dependencies attribute (= every input)"
        assert observed[o.name] <= listed, (
            f"{fmu_path.stem}: {o.name} moved with undeclared {observed[o.name] - listed}"
        )
    listed_any = set().union(*(deps[o.name] for o in outputs))
    observed_any = set().union(*observed.values())
    # No input is declared that moves nothing (G(q) may vanish for one joint of one arm — tau[1] of the
    # WAM does not depend on q[2..7] — so this is checked over all outputs).
    assert observed_any == listed_any, (
        f"{fmu_path.stem}: declared but never moved anything: {listed_any - observed_any}"
    )
    if fmu_path.stem.startswith("PdBaseline"):
        n = sum(1 for o in outputs if o.name.startswith("tau["))
        for i in range(1, n + 1):
            own = {f"{b}[{i}]" for b in ("q", "qd", "q_ref", "qd_ref", "tau_ff")}
            assert own <= observed[f"tau[{i}]"], f"tau[{i}] does not move with {own - observed[f'tau[{i}]']}"
