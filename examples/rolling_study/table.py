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
import re
import statistics as st
import sys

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


def mean_sd(xs, f):
    xs = [x for x in xs if x == x]
    if not xs:
        return "—"
    return f % xs[0] if len(xs) == 1 else (f + " ± " + f) % (st.mean(xs), st.stdev(xs))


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
    """φ and z against μ_r, one line per μ, mean ± sd over seeds: an SVG (standard library)."""
    W, H, M = 360, 260, 50
    panels = [("phi", "packing fraction φ"), ("z", "mean coordination z")]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{H}" '
           'font-family="sans-serif" font-size="12">']
    colours = {0.5: "#1f77b4", 0.75: "#d62728"}
    for p, (q, label) in enumerate(panels):
        x0 = p * W
        pts = {mu: [] for mu in colours}
        for (mu, mur), vs in sorted(groups.items()):
            if mu in pts:
                ys = [v[q] for v in vs]
                sd = st.stdev(ys) if len(ys) > 1 else 0.0
                pts[mu].append((mur, st.mean(ys), sd))
        allx = [x for v in pts.values() for x, _, _ in v] or [0, 1]
        ally = [y + s * k for v in pts.values() for _, y, s in v for k in (-1, 1)] or [0, 1]
        xl, xh = min(allx), max(allx) or 1
        yl, yh = min(ally), max(ally)
        pad = 0.1 * (yh - yl or 1)
        yl, yh = yl - pad, yh + pad
        sx = lambda x: x0 + M + (x - xl) / ((xh - xl) or 1) * (W - 1.5 * M)
        sy = lambda y: H - M + (yl - y) / (yh - yl) * (H - 1.6 * M)
        out.append(f'<rect x="{x0 + M}" y="{0.6 * M}" width="{W - 1.5 * M}" '
                   f'height="{H - 1.6 * M}" fill="none" stroke="#444"/>')
        for k in range(5):
            x = xl + (xh - xl) * k / 4
            y = yl + (yh - yl) * k / 4
            out.append(f'<text x="{sx(x):.1f}" y="{H - M + 16}" text-anchor="middle">{x:g}</text>')
            out.append(f'<text x="{x0 + M - 4}" y="{sy(y) + 4:.1f}" text-anchor="end">{y:.3g}</text>')
        out.append(f'<text x="{x0 + M + (W - 1.5 * M) / 2}" y="{H - 12}" '
                   'text-anchor="middle">rolling friction μ_r</text>')
        out.append(f'<text x="{x0 + M}" y="{0.6 * M - 8}">{label}</text>')
        for mu, v in pts.items():
            c = colours[mu]
            path = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y, _ in v)
            out.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="1.5"/>')
            for x, y, s in v:
                out.append(f'<line x1="{sx(x):.1f}" x2="{sx(x):.1f}" y1="{sy(y - s):.1f}" '
                           f'y2="{sy(y + s):.1f}" stroke="{c}"/>')
                out.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3" fill="{c}"/>')
            if p == 0:
                ly = 0.6 * M + 16 + 16 * list(pts).index(mu)
                out.append(f'<text x="{x0 + W - 0.5 * M - 6}" y="{ly}" fill="{c}" '
                           f'text-anchor="end">μ = {mu}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()
