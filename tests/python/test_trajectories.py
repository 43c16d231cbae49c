"""The minimum-jerk blend and the quintic reference: boundary conditions and analytic derivatives vs
finite differences."""

import numpy as np
from skillfmu_validation.trajectories import min_jerk, quintic

Q0 = np.array([0.1, -0.5, 1.0])
Q1 = np.array([0.7, 0.4, -0.6])


def test_ends_and_holds():
    q, qd, qdd = quintic(Q0, Q1, 2.0, 3.0, np.array([0.0, 2.0, 5.0, 6.0]))
    np.testing.assert_array_equal(q[[0, 1]], [Q0, Q0])
    np.testing.assert_allclose(q[[2, 3]], [Q1, Q1], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(qd, 0.0)
    np.testing.assert_array_equal(qdd, 0.0)


def test_midpoint_and_peak_velocity():
    q, qd, qdd = quintic(Q0, Q1, 2.0, 3.0, 3.5)
    np.testing.assert_allclose(q, (Q0 + Q1) / 2, atol=1e-15)
    np.testing.assert_allclose(qd, 1.875 * (Q1 - Q0) / 3.0, atol=1e-15)  # peak of minimum jerk
    np.testing.assert_allclose(qdd, 0.0, atol=1e-14)


def test_derivatives_match_central_differences():
    t = np.linspace(2.01, 4.99, 200)
    e = 1e-6
    q, qd, qdd = quintic(Q0, Q1, 2.0, 3.0, t)
    qp, qdp, _ = quintic(Q0, Q1, 2.0, 3.0, t + e)
    qm, qdm, _ = quintic(Q0, Q1, 2.0, 3.0, t - e)
    np.testing.assert_allclose(qd, (qp - qm) / (2 * e), rtol=0, atol=1e-8)
    np.testing.assert_allclose(qdd, (qdp - qdm) / (2 * e), rtol=0, atol=1e-7)


def test_min_jerk_blend():
    s, ds, dds = min_jerk(np.array([-0.5, 0.0, 0.5, 1.0, 1.5]))
    np.testing.assert_array_equal(s, [0.0, 0.0, 0.5, 1.0, 1.0])
    np.testing.assert_array_equal(ds[[0, 1, 3, 4]], 0.0)
    np.testing.assert_array_equal(dds, 0.0)
    assert ds[2] == 1.875
    u = np.linspace(0.01, 0.99, 99)
    e = 1e-6
    s, ds, dds = min_jerk(u)
    # the expanded polynomial agrees with the factored one to round-off
    np.testing.assert_allclose(s, 10 * u**3 - 15 * u**4 + 6 * u**5, rtol=0, atol=5e-15)  # measured 4.0e-15 on [0, 1]
    # central differences (h = 1e-6): measured 5.5e-10 for ds and 6.3e-10 for dds; bounds 2x
    np.testing.assert_allclose(ds, (min_jerk(u + e).s - min_jerk(u - e).s) / (2 * e), rtol=0, atol=1.1e-9)
    np.testing.assert_allclose(dds, (min_jerk(u + e).ds - min_jerk(u - e).ds) / (2 * e), rtol=0, atol=1.3e-9)
