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


def arms_joints(t, q, q_ref, arms: dict[str, np.ndarray], path: Path, title: str) -> Path:
    """One column per arm (arms: label -> dof indices), one row per joint: reference vs measured."""
    n = max(len(ix) for ix in arms.values())
    fig, axes = plt.subplots(n, len(arms), figsize=(5 * len(arms), 1.5 * n), sharex=True, squeeze=False)
    for c, (label, ix) in enumerate(arms.items()):
        for r, j in enumerate(ix):
            ax = axes[r, c]
            ax.plot(t, q_ref[:, j], "k--", lw=1, label="reference")
            ax.plot(t, q[:, j], f"C{c}", lw=1, label="measured")
            ax.set_ylabel(f"q[{r + 1}] [rad]", fontsize=8)
            ax.grid(alpha=0.3)
        axes[0, c].set_title(f"{label}")
        axes[-1, c].set_xlabel("t [s]")
    axes[0, 0].legend(loc="upper right", fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def series(
    t, curves: dict[str, np.ndarray], ylabel: str, path: Path, title: str, log: bool = False, bound: float | None = None
) -> Path:
    """Several scalar time series on one axis (e.g. flange drift of each arm); optional bound line."""
    fig, ax = plt.subplots(figsize=(9, 4))
    for i, (label, y) in enumerate(curves.items()):
        ax.plot(t, y, f"C{i}", lw=1, label=label)
    if bound is not None:
        ax.axhline(bound, color="r", lw=0.8, ls="--", label=f"bound {bound:g}")
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
