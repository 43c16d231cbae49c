"""Peg-in-hole assembly figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ... import figures
from ... import peg_in_hole as ph
from .scene import COMPLETION, T_BLEND, T_HOLD1, T_INS, T_SWITCH, T_TASK, TAU_F, Run, phase, profile_eval


def fig_lateral(cases: dict, path: Path) -> Path:
    plt = figures.plt
    n = len(cases)
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.2 * n), sharex=True, squeeze=False)
    for a, (mis, c) in zip(axes[:, 0], cases.items()):
        for key, col in (("fixed", "C3"), ("adapted", "C0")):
            _, lat = c[key].forces()
            a.plot(c[key].t, lat, col, lw=1, label=f"{key} ({'K = kappa' if key == 'fixed' else 'K(x) from Σ(x)'})")
        a.axvline(T_INS + T_HOLD1, color="0.5", lw=0.8, ls="--")
        a.set_ylabel(f"{mis:g} mm\n|F_lat| [N]")
        a.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[0, 0].set_title("Lateral force of the tube on the peg (10 ms low-pass); dashed: start of the absolute phase")
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def fig_sigma(profile: Path, refine: Run, path: Path) -> Path:
    plt = figures.plt
    xs = np.linspace(phase(T_TASK), 1.0, 400)
    sg = profile_eval(profile, xs)
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, lab in enumerate(("rel x (across)", "rel y (across)", "rel z (along)")):
        axes[0].plot(refine.x, refine.sigma[:, 6 + i], f"C{i}", lw=0.4, alpha=0.4)
        axes[0].plot(xs, sg[:, 6 + i], f"C{i}", lw=1.6, label=f"Σ {lab}")
    for i, lab in enumerate(("abs x", "abs y", "abs z")):
        axes[1].plot(refine.x, refine.sigma[:, i], f"C{i}", lw=0.4, alpha=0.4)
        axes[1].plot(xs, sg[:, i], f"C{i}", lw=1.6, label=f"Σ {lab}")
    for a in axes:
        a.set_ylabel("Σ [N/m]")
        a.set_yscale("symlog", linthresh=100)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
        for tt in (T_INS, T_INS + T_HOLD1):
            a.axvline(phase(tt), color="0.5", lw=0.8, ls="--")
    axes[0].set_title(
        f"Encoded Σ(x) (thick) and the refinement-pass estimate (thin), misalignment "
        f"{1e3 * refine.scene.misalignment:g} mm; time runs right to left"
    )
    axes[1].set_xlabel("phase x")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def fig_k(run: Run, path: Path) -> Path:
    plt = figures.plt
    fig, ax = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    for i, lab in enumerate(("rel x", "rel y", "rel z (insertion axis)")):
        ax[0].plot(run.t, run.K[:, 6 + i], f"C{i}", lw=1, label=lab)
    for i, lab in enumerate(("abs x", "abs y", "abs z")):
        ax[1].plot(run.t, run.K[:, i], f"C{i}", lw=1, label=lab)
    for a in ax:
        a.set_ylabel("K in use [N/m]")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    ax[0].set_title(f"Stiffness in use, adapted run, misalignment {1e3 * run.scene.misalignment:g} mm")
    ax[1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def fig_qd(run: Run, path: Path) -> Path:
    plt = figures.plt
    fig, ax = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    for j in range(7):
        ax[0].plot(run.t, run.qd[:, j], lw=0.8, label=f"j{j + 1}")
        ax[1].plot(run.t, run.qd[:, 7 + j], lw=0.8)
    for a, lab in zip(ax, ("arm 1", "arm 2")):
        a.axvline(T_INS + T_HOLD1, color="0.5", lw=0.8, ls="--")
        a.set_ylabel(f"{lab} qd [rad/s]")
        a.grid(alpha=0.3)
    ax[0].legend(ncol=7, fontsize=7)
    ax[0].set_title("Joint velocities (adapted run); dashed: start of the absolute phase (W_a 0 -> 1 just before it)")
    ax[1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def fig_depth(cases: dict, path: Path) -> Path:
    plt = figures.plt
    fig, ax = plt.subplots(figsize=(9, 4))
    for i, (mis, c) in enumerate(cases.items()):
        ax.plot(c["fixed"].t, 1e3 * c["fixed"].depth, f"C{i}", lw=1, ls="--")
        ax.plot(
            c["adapted"].t, 1e3 * c["adapted"].depth, f"C{i}", lw=1, label=f"{mis:g} mm (solid adapted, dashed fixed)"
        )
    s = next(iter(cases.values()))["fixed"].scene
    ax.axhline(1e3 * COMPLETION * s.insertion_depth, color="k", lw=0.6)
    ax.set_ylabel("insertion depth [mm]")
    ax.set_xlabel("t [s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


SWITCH_STYLE = {
    "step": ("--", "step"),
    "ramp": (":", f"raised cosine {T_SWITCH:g} s"),
    "step_blend": ("-.", f"step, FMU re-anchoring ({T_BLEND:g} s blend)"),
    "ramp_blend": ("-", f"raised cosine, FMU re-anchoring ({T_BLEND:g} s blend)"),
}


def fig_switch(cmp: dict, path: Path) -> Path:
    """W_a, arm 1 and arm 2 joint velocities and the 10 ms-filtered joint accelerations (max over the 14
    joints) around the switch, for every variant of switch_comparison."""
    plt = figures.plt
    fig, ax = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for name, c in cmp.items():
        ls, lab = SWITCH_STYLE[name]
        r, plan = c["run"], c["plan"]
        w = (r.t >= plan.t_switch0 - 0.3) & (r.t < plan.t_low0 + 0.6)
        ax[0].plot(r.t[w], r.w_a[w], "k", ls=ls, lw=1, label=f"W_a, {lab}")
        for j in range(7):
            ax[1].plot(r.t[w], r.qd[w, j], f"C{j}", ls=ls, lw=0.9, label=f"j{j + 1}" if name == "ramp_blend" else None)
            ax[2].plot(r.t[w], r.qd[w, 7 + j], f"C{j}", ls=ls, lw=0.9)
        qdd_f = ph.lowpass(np.vstack([np.zeros((1, 14)), np.diff(r.qd, axis=0) / r.h]), TAU_F, r.h)
        m = c["metrics"]
        ax[3].plot(
            r.t[w],
            np.abs(qdd_f[w]).max(axis=1),
            "k",
            ls=ls,
            lw=1,
            label=f"{lab}: max {m['max_abs_qdd_filtered']:.3g} rad/s2, |qd| {m['max_abs_qd']:.2g} rad/s",
        )
    ax[0].set_ylabel("W_a")
    ax[0].legend(fontsize=7)
    ax[0].set_title(
        "W_a 0 -> 1 before the absolute phase (adapted, 1 mm): step (dashed), raised cosine (dotted), and both\n"
        "with the FMU re-anchoring the absolute reference to the actual pose (wa_blend_time; dash-dot, solid)",
        fontsize=8,
    )
    ax[1].set_ylabel("arm 1 qd [rad/s]")
    ax[2].set_ylabel("arm 2 qd [rad/s]")
    ax[1].legend(ncol=7, fontsize=7)
    ax[3].set_ylabel("max_j |qdd_j| [rad/s2]\n(10 ms low-pass)")
    ax[3].set_yscale("log")
    ax[3].legend(fontsize=7)
    for a in ax:
        a.axvline(next(iter(cmp.values()))["plan"].t_low0, color="0.5", lw=0.8, ls=":")
        a.grid(alpha=0.3)
    ax[3].set_xlabel("t [s] (vertical dotted: start of the lowering)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
