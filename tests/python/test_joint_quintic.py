"""JointQuintic streams validation's `trajectories.quintic` (the reference wam_pd tracks): at every
communication point, from a start time before or inside the motion, with any step size."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from skillfmu_validation.experiments import wam_pd
from skillfmu_validation.fmu_io import OpenFmu, indexed
from skillfmu_validation.trajectories import quintic


@pytest.mark.parametrize("t0, h", [(0.0, 1e-3), (3.1, 7e-3)])
def test_the_outputs_are_the_quintic_at_each_communication_point(fmu_file, t0, h):
    with OpenFmu(fmu_file("JointQuintic"), "quintic") as f:
        f.initialize(t0, None, {})  # defaults: wam_pd's Q_A -> Q_B over [2 s, 5 s]
        out = f.port(indexed("q_ref", 7) + indexed("qd_ref", 7) + indexed("qdd_ref", 7))
        got, times = [out.get(f.fmu).copy()], [t0]
        t = t0
        while t < 6.0:
            f.fmu.doStep(t, h)
            t += h
            got.append(out.get(f.fmu).copy())
            times.append(t)
    q, qd, qdd = quintic(wam_pd.Q_A, wam_pd.Q_B, wam_pd.T_HOLD, wam_pd.T_MOVE, np.array(times))
    # the same formula in Rust and numpy: measured 8.9e-16 rad (q), 2.2e-16 rad/s (qd), 0.0 (qdd)
    assert np.max(np.abs(np.array(got) - np.hstack([q, qd, qdd]))) < 1e-13


def test_a_non_positive_duration_is_refused_by_name(fmu_file, capfd):
    with OpenFmu(fmu_file("JointQuintic"), "bad", logging=True) as f, pytest.raises(FMICallException):
        f.initialize(0.0, None, {"duration": 1e-9 / 2})
    assert "duration" in capfd.readouterr().out
