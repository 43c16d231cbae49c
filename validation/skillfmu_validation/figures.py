"""Matplotlib figures of co-simulation results (Agg backend: no display needed)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def joints(res, path: Path, title: str) -> Path:
    n = res.q.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.6 * n), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(res.t, res.q_ref[:, i], "k--", lw=1, label="reference")
        ax.plot(res.t, res.q[:, i], "C0", lw=1, label="measured")
        ax.set_ylabel(f"q[{i + 1}] [rad]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title(title)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def error_and_torque(res, limits: np.ndarray, path: Path, title: str) -> Path:
    n = res.q.shape[1]
    fig, (ax_e, ax_t) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    err = res.q_ref - res.q
    for i in range(n):
        ax_e.plot(res.t, err[:, i], lw=1, label=f"j{i + 1}")
        ax_t.plot(res.t, res.tau[:, i] / limits[i], lw=1, label=f"j{i + 1}")
    ax_e.set_ylabel("q_ref - q [rad]")
    ax_e.set_yscale("symlog", linthresh=1e-5)
    ax_e.legend(ncol=7, fontsize=7)
    ax_e.set_title(title)
    ax_t.axhline(1.0, color="r", lw=0.8)
    ax_t.axhline(-1.0, color="r", lw=0.8)
    ax_t.set_ylabel("tau / continuous limit")
    ax_t.set_xlabel("t [s]")
    for ax in (ax_e, ax_t):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
