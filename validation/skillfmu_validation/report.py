"""target/report/index.html: one section per experiment Result (run_all passes the results it ran;
alone, the results.json files under target/report/ are read back).

    .venv/bin/python -m skillfmu_validation.report
"""

from __future__ import annotations

import html
import json
import sys
from pathlib import Path

from . import paths
from .experiment import Result

# Headline numbers shown per experiment when present (others stay in results.json).
HEADLINE = (
    "final_error_rad",
    "max_abs_error_tracking_rad",
    "rmse_tracking_rad",
    "max_tau_over_limit",
    "badqacc_warnings",
    "steps_per_s",
    "max_flange_drift_mm",
    "max_flange_error_tracking_mm",
    "max_abs_q_diff_1ms_rad",
    "max_abs_q_diff_fine_rad",
    "convergence_ratio",
    "lwr_rms_median_mm",
    "lwr_rms_max_mm",
    "gpr_rms_vs_mean_median_mm",
    "gpr_rms_vs_mean_max_mm",
    "gpr_final_error_3tau_max_mm",
    "reproduction_position_error_at_tau_mm",
    "generalisation_position_error_at_tau_mm",
    "generalisation_orientation_error_at_tau_deg",
    "generalisation_position_error_at_3tau_mm",
)


def _fmt(v) -> str:
    if isinstance(v, list):
        return " ".join(_fmt(x) for x in v)
    if isinstance(v, float):
        return f"{v:.3g}"
    return html.escape(str(v))


def load(root: Path = paths.REPORT_DIR) -> list[Result]:
    """The Results written under root (one <experiment>/results.json each)."""
    out = []
    for f in sorted(root.glob("*/results.json")):
        res = json.loads(f.read_text())
        out.append(Result(f.parent.name, res, res.get("figures", []), res.get("checks", {})))
    return out


def write_index(results: list[Result] | None = None, root: Path = paths.REPORT_DIR) -> Path:
    results = load(root) if results is None else results
    root.mkdir(parents=True, exist_ok=True)
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>skillfmu validation</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}td,th{padding:2px 8px;"
        "text-align:left;font-family:monospace}</style></head><body><h1>skillfmu validation report</h1>",
    ]
    if not results:
        parts.append("<p>No experiment has written results yet.</p>")
    for r in sorted(results, key=lambda r: r.name):
        res = r.metrics
        name = html.escape(r.name)
        form = html.escape(str(res.get("form", "")))
        parts.append(
            f"<h2 id='{name}'>{name}</h2><p>{form} form, <a href='{name}/results.json'>results.json</a></p><table>"
        )
        for key in HEADLINE:
            if key in res:
                parts.append(f"<tr><th>{html.escape(key)}</th><td>{_fmt(res[key])}</td></tr>")
        for key, ok in r.checks.items():
            parts.append(f"<tr><th>check {html.escape(key)}</th><td>{'passed' if ok else 'FAILED'}</td></tr>")
        parts.append("</table>")
        # optional tables: "table" and every "<what>_table", each [header, rows...]
        for key in ["table"] + sorted(k for k in res if k.endswith("_table")):
            if not (isinstance(res.get(key), list) and res[key]):
                continue
            head, *rows = res[key]
            if key != "table":
                parts.append(f"<p><b>{html.escape(key[: -len('_table')])}</b></p>")
            parts.append(
                "<table border='1' style='border-collapse:collapse'><tr>"
                + "".join(f"<th>{html.escape(str(h))}</th>" for h in head)
                + "</tr>"
            )
            parts += ["<tr>" + "".join(f"<td>{_fmt(v)}</td>" for v in row) + "</tr>" for row in rows]
            parts.append("</table>")
        for fig in r.figures:
            parts.append(f"<p><img src='{name}/{html.escape(fig)}' style='max-width:100%'></p>")
    parts.append("</body></html>")
    index = root / "index.html"
    index.write_text("\n".join(parts) + "\n")
    print(f"report: {index} ({len(results)} experiment(s))")
    return index


if __name__ == "__main__":
    write_index()
    sys.exit(0)
