#!/usr/bin/env python3
"""The tables and the figure of docs/loading.md's Janssen silo study, from run.sh's piles.

Usage: python3 table.py STUDY_DIR [FIGURE.svg]
For each pile (STATE-muMU-sSEED/ with run.json, grains.csv, analysis/analysis.json and
analysis/stress_cg.csv): the share of the weight on the side walls (j = −2, −3) and on the
floor (j = −4), the mean mobilisation |ft|/(μ fn) of the wall contacts and of the interior,
and the vertical profile of the coarse-grained stress averaged over the width:
σ_yy(z) fitted to σ∞ (1 − e^(−z/λ)) by least squares (z the depth below the surface, the
mean of the highest grain top in each 1 d column), over w ≤ z ≤ H − 2w (w the kernel
width); K = ⟨σ_xx⟩/⟨σ_yy⟩ over the same depths; λ_slab = W / (2 μ_w K), the 2D slab
balance; beside them the walls' own K_w = (normal force on a wall) / ∫⟨σ_yy⟩ dy and the
friction they mobilise, μ_eff = (shear on a wall) / (its normal force), with the slab length
W / (2 μ_eff K_w); and σ∞ / (ρ_b g λ), 1 for Janssen's form (ρ_b g = M g / (W H)). Then LAMMPS's
share on the walls (lmp-TAG/out.txt) beside ours for the same start settled undamped.
Prints mean ± sample sd over the seeds; writes the profiles and fits as an SVG figure.
Standard library only.
"""
import csv
import json
import math
import os
import re
import statistics as st
import sys

D = 2.5e-3
STATES = [("pile", "as settled (paper's protocol)"), ("undamped", "settled undamped"),
          ("after", "floor lowered 0.05 d, damped"),
          ("after-undamped", "floor lowered 0.05 d, undamped")]
MUS = ["0.3", "0.75"]
SEEDS = [1, 2, 3]


def load(d):
    a = json.load(open(os.path.join(d, "analysis", "analysis.json")))
    r = json.load(open(os.path.join(d, "run.json")))
    return r, a


def surface(d, width):
    cols = {}
    with open(os.path.join(d, "grains.csv")) as f:
        for g in csv.DictReader(f):
            k = int(float(g["x"]) / D)
            top = float(g["y"]) + float(g["radius"])
            cols[k] = max(cols.get(k, 0.0), top)
    return st.mean(cols.values())


def profile(d):
    rows = {}
    with open(os.path.join(d, "analysis", "stress_cg.csv")) as f:
        for p in csv.DictReader(f):
            e = rows.setdefault(int(p["iy"]), [float(p["y_m"]), [], []])
            e[1].append(float(p["sxx"]))
            e[2].append(float(p["syy"]))
    return sorted((y, st.mean(sx), st.mean(sy)) for y, sx, sy in rows.values())


def fit(z, s):
    """σ∞ and λ minimising Σ (s − σ∞(1 − e^(−z/λ)))², σ∞ linear given λ; r²."""
    def sse(lam):
        b = [1 - math.exp(-zi / lam) for zi in z]
        sinf = sum(bi * si for bi, si in zip(b, s)) / sum(bi * bi for bi in b)
        return sum((si - sinf * bi) ** 2 for bi, si in zip(b, s)), sinf
    grid = [D * 10 ** (k / 50) for k in range(0, 200)]
    best = min(grid, key=lambda l: sse(l)[0])
    lo, hi = best / 10 ** 0.02, best * 10 ** 0.02
    for _ in range(60):  # golden section in log λ
        a, b = lo * (hi / lo) ** 0.382, lo * (hi / lo) ** 0.618
        if sse(a)[0] < sse(b)[0]:
            hi = b
        else:
            lo = a
    lam = math.sqrt(lo * hi)
    e, sinf = sse(lam)
    mean = st.mean(s)
    r2 = 1 - e / sum((si - mean) ** 2 for si in s)
    return sinf, lam, r2


def reading(state, mu, seed, top):
    d = os.path.join(top, f"{state}-mu{mu}-s{seed}")
    if not os.path.exists(os.path.join(d, "analysis", "analysis.json")):
        return None
    r, a = load(d)
    fb = a["force_balance"]
    by = {b["j"]: b for b in fb["boundaries"]}
    walls = [by[j] for j in (-2, -3) if j in by]
    width = r["config"]["domain"]["width"]
    g = r["config"]["domain"]["gravity"]
    w = a["stress"]["coarse_grained"]["width_m"]
    h = surface(d, width)
    prof = profile(d)
    pts = [(h - y, sx, sy) for y, sx, sy in prof if w <= h - y <= h - 2 * w]
    z = [p[0] for p in pts]
    sinf, lam, r2 = fit(z, [p[2] for p in pts])
    k = st.mean(p[1] for p in pts) / st.mean(p[2] for p in pts)
    # the walls' own reading: K_w = (normal force on a wall) / ∫⟨σ_yy⟩ dy over the pile's
    # height, and the friction they mobilise, μ_eff = (shear on them) / (normal force)
    dy = prof[1][0] - prof[0][0]
    int_syy = sum(sy for y, _, sy in prof if 0 <= y <= h) * dy
    normal = st.mean(abs(b["force_N"][0]) for b in walls)
    shear = st.mean(abs(b["force_N"][1]) for b in walls)
    k_w, mu_eff = normal / int_syy, shear / normal
    rho_g = fb["weight_N"] / (width * h)
    nw = sum(b["contacts"] for b in walls)
    mob = sum(b["mobilisation_mean"] * b["contacts"] for b in walls) / nw if nw else float("nan")
    return {
        "walls": sum(b["weight_share"] for b in walls),
        "floor": by.get(-4, {}).get("weight_share", float("nan")),
        "K": k, "lam_W": lam / width, "slab_W": 1 / (2 * float(mu) * k), "r2": r2,
        "K_w": k_w, "mu_eff": mu_eff, "eff_W": 1 / (2 * mu_eff * k_w),
        "janssen": sinf / (rho_g * lam), "mob_wall": mob,
        "mob_in": fb["interior_mobilisation_mean"], "steps": r["steps"],
        "residual": fb["residual_share"],
        "curve": [(zi / width, sy / (rho_g * width)) for zi, _, sy in
                  [(h - y, sx, sy) for y, sx, sy in prof if 0 <= h - y <= h]],
        "fit": (sinf / (rho_g * width), lam / width), "H_W": h / width,
        "fit_range": (w / width, (h - 2 * w) / width),
        "weight": fb["weight_N"],
    }


def lammps_walls(top, mu, seed, weight):
    p = os.path.join(top, f"lmp-mu{mu}-s{seed}", "out.txt")
    if not os.path.exists(p):
        return None
    f = {}
    for line in open(p):
        m = re.match(r"force on (\w+): (\S+) (\S+)", line)
        if m:
            f[m.group(1)] = (float(m.group(2)), float(m.group(3)))
    steps = [int(m.group(1)) for m in re.finditer(r"condition for fix-id settled met on step (\d+)",
                                                  open(p).read())]
    return {"walls": -(f["wall0"][1] + f["wall1"][1]) / weight,
            "floor": -f["wall2"][1] / weight, "steps": steps[0] if steps else None}


def ms(v, fmt):
    v = [x for x in v if x is not None and not math.isnan(x)]
    if not v:
        return "–"
    if len(v) == 1:
        return fmt % v[0]
    return (fmt % st.mean(v)) + " ± " + (fmt % st.stdev(v))


def svg(readings, path):
    """Two panels (μ): σ_yy/(ρ_b g W) against z/W, as settled and after the floor is
    lowered (every seed), with the fits and the hydrostatic line."""
    wpx, hpx, m = 360, 300, 50
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * wpx + 40}" height="{hpx + 80}" '
           'font-family="sans-serif" font-size="12">', '<rect width="100%" height="100%" fill="white"/>']
    colours = {"pile": "#1f77b4", "after": "#d62728"}
    for k, mu in enumerate(MUS):
        x0 = 20 + k * (wpx + 10)
        curves = [(s, r) for (s, mm, _), r in readings.items() if mm == mu and s in colours and r]
        zmax = max([max(c[0] for c in r["curve"]) for _, r in curves] + [1.0])
        smax = max([max(c[1] for c in r["curve"]) for _, r in curves] + [0.1]) * 1.1
        px = lambda z: x0 + m + (wpx - m - 10) * z / zmax
        py = lambda s: hpx - (hpx - 30) * s / smax
        out.append(f'<rect x="{x0 + m}" y="30" width="{wpx - m - 10}" height="{hpx - 30}" '
                   'fill="none" stroke="#444"/>')
        out.append(f'<text x="{x0 + m}" y="22">μ = μ_w = {mu}</text>')
        for q in range(0, int(4 * zmax) + 1):
            t = q / 4
            out.append(f'<line x1="{px(t)}" y1="{hpx}" x2="{px(t)}" y2="{hpx + 4}" stroke="#444"/>')
            out.append(f'<text x="{px(t) - 8}" y="{hpx + 16}">{t:g}</text>')
        # the depths left out of the fits: within w of the surface, 2w of the floor
        for s_, r in curves[:1]:
            for a, b in [(0, r["fit_range"][0]), (r["fit_range"][1], zmax)]:
                out.append(f'<rect x="{px(a)}" y="30" width="{px(b) - px(a)}" height="{hpx - 30}" '
                           'fill="#000" fill-opacity="0.06"/>')
        for t in [smax * i / 4 for i in range(5)]:
            out.append(f'<text x="{x0 + 8}" y="{py(t) + 4}">{t:.2f}</text>')
        # hydrostatic σ = ρ_b g z
        out.append(f'<line x1="{px(0)}" y1="{py(0)}" x2="{px(min(zmax, smax))}" '
                   f'y2="{py(min(zmax, smax))}" stroke="#999" stroke-dasharray="2,3"/>')
        for s, r in curves:
            pts = " ".join(f"{px(z):.1f},{py(v):.1f}" for z, v in r["curve"])
            out.append(f'<polyline points="{pts}" fill="none" stroke="{colours[s]}" '
                       'stroke-opacity="0.6"/>')
            sinf, lam = r["fit"]
            fpts = " ".join(f"{px(z):.1f},{py(sinf * (1 - math.exp(-z / lam))):.1f}"
                            for z in [zmax * i / 60 for i in range(61)])
            out.append(f'<polyline points="{fpts}" fill="none" stroke="{colours[s]}" '
                       'stroke-dasharray="6,3"/>')
        out.append(f'<text x="{x0 + m + 60}" y="{hpx + 32}">depth z / W</text>')
    out.append(f'<text x="20" y="{hpx + 52}">σ_yy / (ρ_b g W), the width-averaged coarse-grained '
               'field, every seed: <tspan fill="#1f77b4">as settled</tspan>, '
               '<tspan fill="#d62728">floor lowered 0.05 d</tspan></text>')
    out.append(f'<text x="20" y="{hpx + 67}">dashed: fits σ∞(1 − e^(−z/λ)); dotted: hydrostatic '
               'ρ_b g z; grey: depths not fitted (the kernel reaches past the surface or the floor)</text>')
    out.append("</svg>")
    open(path, "w").write("\n".join(out))


def main():
    top = sys.argv[1]
    figure = sys.argv[2] if len(sys.argv) > 2 else os.path.join(top, "janssen.svg")
    readings = {(s, mu, seed): reading(s, mu, seed, top)
                for s, _ in STATES for mu in MUS for seed in SEEDS}
    cols = [("walls share", "walls", "%.3f"), ("floor share", "floor", "%.3f"),
            ("K", "K", "%.3f"), ("λ/W fit", "lam_W", "%.2f"), ("λ_slab/W", "slab_W", "%.2f"),
            ("K_w", "K_w", "%.3f"), ("μ_eff", "mu_eff", "%.3f"), ("W/(2 μ_eff K_w)/W", "eff_W", "%.2f"),
            ("fit r²", "r2", "%.3f"), ("σ∞/(ρ_b g λ)", "janssen", "%.2f"),
            ("wall mobilisation", "mob_wall", "%.2f"), ("interior mobilisation", "mob_in", "%.2f"),
            ("residual", "residual", "%.1e"), ("steps", "steps", "%.0f")]
    print("| μ = μ_w | state | seeds | " + " | ".join(c[0] for c in cols) + " |")
    print("|---" * (len(cols) + 3) + "|")
    for mu in MUS:
        for s, label in STATES:
            rs = [readings[(s, mu, k)] for k in SEEDS if readings[(s, mu, k)]]
            if not rs:
                continue
            cells = [ms([r[key] for r in rs], fmt) for _, key, fmt in cols]
            print(f"| {mu} | {label} | {len(rs)} | " + " | ".join(cells) + " |")
    print()
    print("| μ = μ_w | seed | walls share, forcechain undamped | walls share, LAMMPS | "
          "floor share, forcechain | floor share, LAMMPS | steps, forcechain | steps, LAMMPS |")
    print("|---|---|---|---|---|---|---|---|")
    for mu in MUS:
        ours_w, theirs_w = [], []
        for seed in SEEDS:
            ours = readings[("undamped", mu, seed)]
            if not ours:
                continue
            theirs = lammps_walls(top, mu, seed, ours["weight"])
            if not theirs:
                continue
            ours_w.append(ours["walls"])
            theirs_w.append(theirs["walls"])
            print(f"| {mu} | {seed} | {ours['walls']:.4f} | {theirs['walls']:.4f} | "
                  f"{ours['floor']:.4f} | {theirs['floor']:.4f} | {ours['steps']} | {theirs['steps']} |")
        if ours_w:
            print(f"| {mu} | mean ± sd | {ms(ours_w, '%.4f')} | {ms(theirs_w, '%.4f')} | | | | |")
    svg(readings, figure)
    print(f"\nfigure: {figure}")


if __name__ == "__main__":
    main()
