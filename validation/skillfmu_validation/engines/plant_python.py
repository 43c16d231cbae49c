"""validation's Python MuJoCo plant in the place of a scenario's MujocoPlant unit (lockstep.run's
`python_plant`): the model perturbed_plant.py generates for the robot with the unit's .ssv values
(mass_scale, payload.mass / com / inertia, timestep, q0, qd0), stepped as cosim.lockstep steps it:
begin_step = mj_step1 (kinematics at t_k), the controllers run, do_step = ctrl <- tau, mj_step2 (and
further mj_step for a communication step of several physics steps). The scheduled push (the unit's
push_schedule.t0, duration, ramp, f: the raised cosine the MujocoPlant evaluates) is applied as
experiments/admittance_contact.py applies its push: xfrc_applied on the payload body with its line of
action through the flange origin, and the measured wrench (f_ext, m_ext) is that push, exactly (zero
without one: this plant has no contact), as the Python experiments feed it.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .. import paths, perturbed_plant
from .. import robot as robot_mod
from ..plant import badqacc


class Buffer:
    """The part of fmu_io.RealPort the wiring uses: names and a value array."""

    def __init__(self, names: list[str]):
        self.names = list(names)
        self.n = len(names)
        self.values = np.zeros(self.n)


def _index(name: str, base: str) -> int | None:
    """i - 1 for `base[i]`, else None."""
    if name.startswith(base + "[") and name.endswith("]"):
        return int(name[len(base) + 1 : -1]) - 1
    return None


class PythonPlant:
    def __init__(self, unit, robot: str):
        self.name = unit.name
        par = dict(unit.parameters)
        rob = robot_mod.load(paths.robot_file(robot))
        n = rob.n
        mass = par.get("payload.mass", 0.0)
        inertia = [par.get(f"payload.inertia[{i}]", 0.0) for i in (1, 2, 3)]
        if mass > 0.0 and (max(inertia) != min(inertia) or inertia[0] <= 0.0):
            raise ValueError(f"{self.name}: perturbed_plant's payload is a solid sphere, inertia {inertia} is not")
        kw = {
            "mass_scale": par.get("mass_scale", 1.0),
            "payload_mass": mass,
            "payload_com": tuple(par.get(f"payload.com[{i}]", 0.0) for i in (1, 2, 3)),
            "timestep": par.get("timestep", 0.001),
        }
        if mass > 0.0:
            kw["payload_radius"] = math.sqrt(inertia[0] / (0.4 * mass))  # I = 2/5 m r^2
        self.m = perturbed_plant.load_model(rob, **kw)
        self.d = mujoco.MjData(self.m)
        self.d.qpos[:] = [par.get(f"q0[{i}]", 0.0) for i in range(1, n + 1)]
        self.d.qvel[:] = [par.get(f"qd0[{i}]", 0.0) for i in range(1, n + 1)]
        self.site = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_SITE, "flange")
        self.inputs = Buffer(unit.inputs.names)
        self.outputs = Buffer(unit.outputs.names)
        self.recorded = Buffer(unit.recorded.names)
        self.tau_index = np.array([self._input_index(x) for x in self.inputs.names], dtype=int)
        if any(x.startswith("push") for x in self.inputs.names) or any(
            par.get(f"push_schedule.m[{i}]", 0.0) != 0.0 for i in (1, 2, 3)
        ):
            raise KeyError(f"{self.name}: the Python plant takes a scheduled push force only")
        self.schedule = [par.get(f"push_schedule.{k}", 0.0) for k in ("t0", "duration", "ramp")]
        self.push_f = np.array([par.get(f"push_schedule.f[{i}]", 0.0) for i in (1, 2, 3)])
        self.push = np.zeros(3)
        self.body = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, "payload")
        self.readers = {x: self._reader(x) for x in self.outputs.names + self.recorded.names}
        self.parameters = unit.parameters

    def _input_index(self, name: str) -> int:
        i = _index(name, "tau")
        if i is None:
            raise KeyError(f"{self.name}: the Python plant takes tau[i] inputs only, not {name!r}")
        return i

    def _reader(self, name: str):
        d = self.d
        for base, arr in (("q", lambda: d.qpos), ("qd", lambda: d.qvel)):
            i = _index(name, base)
            if i is not None:
                return lambda arr=arr, i=i: arr()[i]
        i = _index(name, "p")
        if i is not None:
            return lambda i=i: d.site_xpos[self.site][i]
        i = _index(name, "f_ext")
        if i is not None:
            return lambda i=i: self.push[i]
        if _index(name, "m_ext") is not None:
            return lambda: 0.0
        raise KeyError(f"{self.name}: the Python plant has no output {name!r}")

    def set_parameters(self) -> None:
        """Applied when the model was built."""

    def enter_initialization(self) -> None:
        mujoco.mj_kinematics(self.m, self.d)

    def exit_initialization(self) -> None:
        pass

    def set_inputs(self) -> None:
        self.d.ctrl[self.tau_index] = self.inputs.values
        if self.schedule[1] > 0.0:
            d, b = self.d, self.body
            d.xfrc_applied[b, :3] = self.push
            d.xfrc_applied[b, 3:] = np.cross(d.site_xpos[self.site] - d.xipos[b], self.push)

    def get_outputs(self) -> None:
        self.outputs.values[:] = [self.readers[x]() for x in self.outputs.names]

    def record(self) -> np.ndarray:
        self.recorded.values[:] = [self.readers[x]() for x in self.recorded.names]
        return self.recorded.values

    def begin_step(self, t: float) -> None:
        """mj_step1, and the push from t (its f_ext is what the controllers measure at t)."""
        mujoco.mj_step1(self.m, self.d)
        t0, length, ramp = self.schedule
        if length > 0.0:
            x = min(t - t0, t0 + length - t)  # docs/methods.md §I.7 (admittance_contact's)
            w = 0.5 * (1.0 - np.cos(np.pi * np.clip(x / ramp, 0.0, 1.0))) if ramp > 0.0 else float(x >= 0.0)
            self.push[:] = w * self.push_f

    def do_step(self, t: float, h: float) -> None:
        sub = int(round(h / self.m.opt.timestep))
        if sub < 1 or abs(sub * self.m.opt.timestep - h) > 1e-12:
            raise ValueError(f"{self.name}: step {h} s is not a whole multiple of the physics step")
        mujoco.mj_step2(self.m, self.d)
        for _ in range(sub - 1):
            mujoco.mj_step(self.m, self.d)

    @property
    def badqacc(self) -> int:
        return badqacc(self.d)

    def end(self, ok: bool) -> None:
        pass
