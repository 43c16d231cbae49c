"""Kinesthetic refinement figures."""

from __future__ import annotations

from pathlib import Path

from .nominal import STANDOFF, T_SEG0, T_SEG1, ZETA, tip_distance


def make_figures(out_dir: Path, tables, logs, final, enc, xs, scene) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = []
    # nominal path per cycle vs hole axis (relative coordinates: p_r,y against the tip distance)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    span0 = tables[0].rel()[0, 2]
    for i, tb in enumerate(tables):
        pr = tb.rel()
        dist = STANDOFF - (span0 - pr[:, 2])
        ax.plot(dist * 1e3, pr[:, 1] * 1e3, lw=1.2, label="demonstration" if i == 0 else f"after cycle {i}")
    ax.axhline(0, color="k", lw=1.5, ls="--", label="hole axis")
    ax.axvspan(tip_distance(T_SEG1) * 1e3, tip_distance(T_SEG0) * 1e3, color="C1", alpha=0.08, label="pushed segment")
    ax.axvline(0, color="grey", lw=0.8)
    ax.text(1, ax.get_ylim()[1] * 0.9, "tube mouth", fontsize=8)
    ax.invert_xaxis()
    ax.set_xlabel("peg tip distance before the tube mouth along the nominal [mm]")
    ax.set_ylabel("nominal lateral p_r,y [mm]")
    ax.set_title(f"Kinesthetic refinement: nominal relative path per cycle (§D.3, zeta = {ZETA:.1f})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "nominal_per_cycle.png", dpi=110)
    plt.close(fig)
    names.append("nominal_per_cycle.png")
    # nu(t)
    fig, axes = plt.subplots(len(logs) + 1, 1, figsize=(9, 2.0 * (len(logs) + 1)), sharex=False)
    for ax, log in zip(axes, logs + [final]):
        ax.plot(log.t, log.nu, "C0", lw=1, label="nu (§D.2, measured)")
        ax.plot(log.t, log.nu_des, "k--", lw=0.8, label="operator intent")
        ax2 = ax.twinx()
        ax2.plot(log.t, log.te, "C2", lw=0.8)
        ax2.set_ylabel("demo time [s]", color="C2", fontsize=8)
        for s in log.swaps:
            ax.axvline(s["t"], color="r", lw=0.8)
        ax.set_ylabel(log.label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower left")
    axes[-1].set_xlabel("t [s] (red: direction change, model re-encoded and swapped)")
    fig.tight_layout()
    fig.savefig(out_dir / "nu.png", dpi=100)
    plt.close(fig)
    names.append("nu.png")
    # Σ(x)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, lab in enumerate(("rel x (lateral)", "rel y (lateral)", "rel z (insertion)")):
        a1.plot(xs, final.sigma[:, 6 + i], f"C{i}", lw=0.8, label=f"recorded {lab}")
        if enc is not None:
            a1.plot(xs, enc[:, 6 + i], f"C{i}--", lw=1.5, label=f"encoded {lab}")
    a1.set_ylabel("Sigma_r [N/m]")
    a1.invert_xaxis()
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3)
    a1.set_title("Final pass: effective stiffness (§E.4) vs phase x, and its RBF encoding")
    a2.plot(xs, final.depth * 1e3, "k", lw=1)
    a2.set_ylabel("insertion depth [mm]")
    a2.set_xlabel("phase x")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "sigma.png", dpi=110)
    plt.close(fig)
    names.append("sigma.png")
    return names
