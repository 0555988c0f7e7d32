#!/usr/bin/env python3
"""The table and figure of study a in docs/contact-models.md (the paper's pile with rolling
resistance), from the sweeps of run.sh.

Usage: python3 table.py DIR [FIGURE.svg]
DIR holds murMU_R/ (one `forcechain paper` directory per μ_r). Prints one row per (μ, μ_r):
mean ± sample sd over seeds of φ, z, z without rattlers, the MLE gamma fit of P(f) (α, β),
the force-weighted least-squares fit (k, α, β, peak), the θ(f) slope k, the rolling and
sliding mobilisations, and the steps. With FIGURE.svg, draws φ and z against μ_r (mean ± sd
over seeds, one line per μ). Standard library only.
"""
import glob
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from studyplot import mean_sd, points, svg_panels  # noqa: E402

COLS = [("φ", "phi", "%.3f"), ("z", "z", "%.2f"), ("z w/o rattlers", "znr", "%.2f"),
        ("MLE α", "a_mle", "%.2f"), ("MLE β", "b_mle", "%.2f"), ("p_w LS k", "k_w", "%.2f"),
        ("p_w LS α", "a_w", "%.2f"), ("p_w LS β", "b_w", "%.2f"), ("p_w peak", "peak_w", "%.2f"),
        ("θ slope k", "theta", "%.3f"), ("rolling mob.", "mob_r", "%.2f"),
        ("sliding mob.", "mob_s", "%.2f"), ("steps", "steps", "%.0f")]


def reading(d):
    a = os.path.join(d, "analysis", "analysis.json")
    if not os.path.exists(a):
        return None
    r, A = json.load(open(os.path.join(d, "run.json"))), json.load(open(a))
    c, pf, w = A["coordination"], A["pf"], A["pf_weighted"]["fit_least_squares"]
    fb = A.get("force_balance") or {}
    nan = float("nan")
    return dict(mu=r["config"]["material"]["friction"],
                mur=r["config"]["material"].get("rolling_friction", 0.0),
                phi=A["packing_fraction"], z=c["mean"], znr=c["mean_without_rattlers"],
                a_mle=pf["fit_mle"]["alpha"], b_mle=pf["fit_mle"]["beta"], k_w=w["k"],
                a_w=w["alpha"], b_w=w["beta"], peak_w=w["peak_f"],
                theta=A["angle"]["force"].get("fit_k") or nan,
                mob_r=fb.get("interior_rolling_mobilisation_mean") or nan,
                mob_s=fb.get("interior_mobilisation_mean") or nan, steps=r["steps"])


def main():
    groups = {}
    for d in sorted(glob.glob(os.path.join(sys.argv[1], "mur*", "runs", "*", "*", ""))):
        v = reading(d.rstrip("/"))
        if v:
            groups.setdefault((v["mu"], v["mur"]), []).append(v)
    print("| μ | μ_r | n | " + " | ".join(c[0] for c in COLS) + " |")
    print("|---|---|---|" + "---|" * len(COLS))
    for (mu, mur), vs in sorted(groups.items()):
        cells = [mean_sd([v[k] for v in vs], f) for _, k, f in COLS]
        print(f"| {mu:g} | {mur:g} | {len(vs)} | " + " | ".join(cells) + " |")
    if len(sys.argv) > 2:
        open(sys.argv[2], "w").write(figure(groups))


def figure(groups):
    """φ and z against μ_r, one line per μ, mean ± sd over seeds."""
    panels = [dict(label=label, xlabel="rolling friction μ_r",
                   series=[(f"μ = {mu}", points(groups, lambda k, mu=mu: k[1] if k[0] == mu else None, q))
                           for mu in (0.5, 0.75)])
              for q, label in [("phi", "packing fraction φ"), ("z", "mean coordination z")]]
    return svg_panels(panels, "The paper's pile with rolling resistance (epsd), mean ± sd over seeds")


if __name__ == "__main__":
    main()
