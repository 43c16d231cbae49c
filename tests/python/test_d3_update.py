"""`skillfmu refine` (the Rust §D.3 update, controllers::dmp::refinement), directly and through the
kinesthetic refinement experiment's `d3_update`, against an independent numpy transcription (docs/methods.md §D.3) on a synthetic two-arm table and pass: the ν window
with a validity mask, interpolation in demonstration time of an unsorted pass, and the orthogonal projection."""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import geometry as geo
from skillfmu_validation import skills
from skillfmu_validation.experiments.kinesthetic_refinement import d3_update
from skillfmu_validation.experiments.kinesthetic_refinement.nominal import NU_UPDATE_MIN, ZETA, Table, _sign_continuous
from skillfmu_validation.experiments.kinesthetic_refinement.refinement import _names, _write

# Measured max |Rust - numpy| over every table entry: positions 0 (5.6e-17 with the orthogonal projection),
# quaternions 1.1e-16 (the two quaternion log/exp differ in their last bits); bound = 10 x the largest measured.
BOUND = 1.1e-15


# The independent reference: the numpy transcription of §D.3 that the experiment used before it called the
# Rust update.
def numpy_d3_update(
    table: Table,
    te: np.ndarray,
    exec_p1,
    exec_q1,
    exec_p2,
    exec_q2,
    dmp_p1,
    dmp_q1,
    dmp_p2,
    dmp_q2,
    zeta: float = ZETA,
    orthogonal: bool = True,
    nu=None,
    tangent=None,
    valid=None,
) -> tuple[Table, np.ndarray]:
    """Apply §D.3 (module docstring) with one pass's samples (demo-time te per sample, monotone
    direction) to the table samples inside [min te, max te] of the samples with |nu| >= NU_UPDATE_MIN
    (nu given; the turning points, where the DMP stands nearly still while the robot's transient
    settles, carry no information about where the operator wants the path). orthogonal: the position deviation's
    component along the path tangent is dropped (module docstring). Returns the new table and the
    mask of updated samples."""
    new = table.copy()
    if nu is not None:  # only where the operator moved along the path (not the turning points)
        keep = np.abs(nu) >= NU_UPDATE_MIN
        if valid is not None:
            keep &= np.asarray(valid, bool)
        if not keep.any():
            return new, np.zeros(len(table.t), bool)
        te, exec_p1, exec_q1, exec_p2, exec_q2, dmp_p1, dmp_q1, dmp_p2, dmp_q2 = (
            np.asarray(a)[keep] for a in (te, exec_p1, exec_q1, exec_p2, exec_q2, dmp_p1, dmp_q1, dmp_p2, dmp_q2)
        )
        if tangent is not None:
            tangent = np.asarray(tangent)[keep]
    order = np.argsort(te, kind="stable")
    te_s = te[order]
    lo, hi = te_s[0], te_s[-1]
    mask = (table.t >= lo) & (table.t <= hi)
    if not mask.any():
        return new, mask
    tj = table.t[mask]

    def interp(a):
        a = np.asarray(a)[order]
        return np.column_stack([np.interp(tj, te_s, a[:, i]) for i in range(a.shape[1])])

    if orthogonal:
        # world direction of the streamed nominal path (both arms move along it), from the DMP's own
        # velocity in the pass (smooth; not differences of the table, whose small wiggles would tilt
        # the tangent and leak the large along-path deviation of the turning points into the lateral
        # update, a positive feedback seen in a prototype), sign-aligned before interpolation
        tg = np.asarray(tangent, float)
        tg = tg / np.linalg.norm(tg, axis=1, keepdims=True)
        tg *= np.where(tg @ tg[len(tg) // 2] < 0, -1.0, 1.0)[:, None]
        uw = interp(tg)
        uw /= np.linalg.norm(uw, axis=1, keepdims=True)
    for arm, (ep, eq, dp, dq) in enumerate(((exec_p1, exec_q1, dmp_p1, dmp_q1), (exec_p2, exec_q2, dmp_p2, dmp_q2))):
        dpos = interp(np.asarray(ep) - np.asarray(dp))
        if orthogonal:
            dpos -= np.einsum("ij,ij->i", dpos, uw)[:, None] * uw
        # rotation deviation as the half-angle log of q * conj(q_dmp), compared modulo sign (quat_log
        # canonicalises w >= 0), interpolated as a vector (small angles)
        dlog = interp(np.array([geo.quat_log(geo.quat_mul(a, geo.quat_conj(b))) for a, b in zip(eq, dq)]))
        P = new.p1 if arm == 0 else new.p2
        Q = new.q1 if arm == 0 else new.q2
        P[mask] += zeta * dpos
        Q[mask] = np.array([geo.quat_mul(geo.quat_exp(zeta * v), q) for v, q in zip(dlog, Q[mask])])
        Q[:] = _sign_continuous(Q / np.linalg.norm(Q, axis=1, keepdims=True))
    return new, mask


def _quat(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis, axis=-1, keepdims=True)
    return np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], axis=1)


def _scene():
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 2.0, 1001)
    s = t / 2.0
    table = Table(
        t,
        np.column_stack([0.4 + 0.2 * s, 0.1 * np.sin(np.pi * s), 0.3 + 0.0 * s]),
        _quat(np.tile([0.0, 0.0, 1.0], (len(t), 1)), 0.4 * s),
        np.column_stack([0.4 + 0.2 * s, -0.2 + 0.1 * np.sin(np.pi * s), 0.3 + 0.05 * s]),
        _quat(np.tile([0.2, 1.0, 0.1], (len(t), 1)), 2.5 + 0.3 * s),
    )
    # A pass over demonstration times 0.3 … 1.6 s at its own (uneven, partly reversed) sampling.
    m = 700
    te = np.sort(rng.uniform(0.3, 1.6, m))
    te[100:140] = te[100:140][::-1]
    nu = 0.8 * np.cos(np.linspace(0.0, 3.0, m))
    valid = np.ones(m, bool)
    valid[:25] = False

    def at(a):
        return np.column_stack([np.interp(te, t, a[:, i]) for i in range(a.shape[1])])

    cmd = [at(table.p1), at(table.q1), at(table.p2), at(table.q2)]
    cmd[1] /= np.linalg.norm(cmd[1], axis=1, keepdims=True)
    cmd[3] /= np.linalg.norm(cmd[3], axis=1, keepdims=True)
    bump = np.sin(np.pi * (te - 0.3) / 1.3)[:, None] ** 2
    exe_p1 = cmd[0] + bump * np.array([0.004, 0.02, -0.01])
    exe_p2 = cmd[2] + bump * np.array([-0.01, 0.005, 0.015])
    tilt = _quat(np.tile([1.0, 0.3, 0.0], (m, 1)), 0.15 * bump[:, 0])
    exe_q1 = np.array([geo.quat_mul(a, b) for a, b in zip(tilt, cmd[1])])
    exe_q2 = -np.array([geo.quat_mul(b, a) for a, b in zip(tilt, cmd[3])])  # other hemisphere: sign-free
    tangent = np.column_stack([np.ones(m), 0.2 * np.cos(np.pi * te / 2), 0.1 * np.ones(m)])
    tangent[::7] *= -1.0
    pass_ = dict(te=te, exe=[exe_p1, exe_q1, exe_p2, exe_q2], cmd=cmd, nu=nu, valid=valid, tangent=tangent)
    return table, pass_


@pytest.mark.parametrize("orthogonal", [False, True])
def test_the_experiment_refines_through_the_rust_update(orthogonal):
    table, ps = _scene()
    kw = dict(zeta=0.8, orthogonal=orthogonal, nu=ps["nu"], tangent=ps["tangent"], valid=ps["valid"])
    want, want_mask = numpy_d3_update(table, ps["te"], *ps["exe"], *ps["cmd"], **kw)
    assert want_mask.any() and not want_mask.all()
    got, got_mask = d3_update(table, ps["te"], *ps["exe"], *ps["cmd"], **kw)  # `skillfmu refine`
    np.testing.assert_array_equal(got_mask, want_mask)
    np.testing.assert_array_equal(got.t, table.t)
    worst = {}
    for name, g, w, before in (
        ("p1", got.p1, want.p1, table.p1),
        ("q1", got.q1, want.q1, table.q1),
        ("p2", got.p2, want.p2, table.p2),
        ("q2", got.q2, want.q2, table.q2),
    ):
        worst[name] = np.abs(g - w).max()
        # the update really moved the table (the comparison is not of two unchanged copies)
        assert np.abs(w - before).max() > 1e-3, name
    print(f"orthogonal={orthogonal}: max |Rust - numpy| " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    assert max(worst.values()) < BOUND, worst


def test_refine_cli_refuses_a_bad_zeta(tmp_path):
    table, ps = _scene()
    _write(tmp_path / "table.csv", ["t", *_names("arm1")], [table.t, table.p1, table.q1])
    _write(
        tmp_path / "pass.csv",
        ["te", *_names("arm1.exec"), *_names("arm1.dmp")],
        [ps["te"], ps["exe"][0], ps["exe"][1], ps["cmd"][0], ps["cmd"][1]],
    )
    with pytest.raises(skills.CliError, match="zeta = 1.5"):
        args = ["refine", "--table", tmp_path / "table.csv", "--pass", tmp_path / "pass.csv"]
        skills.run(args + ["--zeta", 1.5, "--out", tmp_path / "new.csv"])
