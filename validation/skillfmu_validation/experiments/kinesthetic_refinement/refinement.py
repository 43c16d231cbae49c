"""§D.3 refinement of the demonstration table from an executed pass (equations.md §D.3)."""

from __future__ import annotations

import numpy as np

from ... import geometry as geo
from .nominal import NU_UPDATE_MIN, ZETA, Table, _sign_continuous


def d3_update(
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
