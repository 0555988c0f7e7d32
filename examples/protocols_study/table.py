#!/usr/bin/env python3
"""The tables of docs/protocols.md from the piles of the study.

Usage: python3 table.py STUDY_DIR [LATTICE_PAPER_DIR]
STUDY_DIR holds LABEL-muMU-sSEED/ (run.json, analysis/analysis.json) and LABEL-muMU-sSEED.time
(written by run.sh); LATTICE_PAPER_DIR is a `forcechain paper --grains 3000 --friction
0,0.3,0.75 --seeds 3` directory whose mindlin-deresiewicz piles give the lattice rows.
Prints the study table (mean ± sample sd over seeds) and, per μ, the least-squares line
φ = a + b z over every pile (z without rattlers), with φ at the isostatic contact number
(3 for frictional discs, 4 for frictionless ones) and the z it needs for the paper's φ.
Standard library only.
"""
import glob
import json
import os
import re
import statistics as st
import sys

ORDER = ["lattice", "g0.2", "g0.7", "rain", "rain-g0.2", "rain8k-g0.2", "gas",
         "rough-g0.2", "rainrough-g0.2", "gasrough-g0.7"]
COLS = [("φ", "phi", "%.3f"), ("z", "z", "%.2f"), ("z w/o rattlers", "znr", "%.2f"),
        ("z, gap < 10⁻² d", "z2", "%.2f"), ("MLE α", "a_mle", "%.2f"), ("MLE β", "b_mle", "%.2f"),
        ("p_w LS k", "k_w", "%.2f"), ("p_w LS α", "a_w", "%.2f"), ("p_w LS β", "b_w", "%.2f"),
        ("p_w peak", "peak_w", "%.2f"), ("θ slope k", "theta", "%.3f"), ("steps", "steps", "%.0f"),
        ("CPU s", "cpu", "%.0f")]
PAPER = {0.0: (0.82, 5.2), 0.75: (0.74, 3.8)}


def cpu_seconds(d):
    try:
        m = re.search(r"([\d.]+) s wall ([\d.]+) s user", open(d + ".time").read())
        return float(m.group(2)) if m else float("nan")
    except OSError:
        return float("nan")


def reading(d, cpu):
    a = os.path.join(d, "analysis", "analysis.json")
    if not os.path.exists(a):
        return None
    r, A = json.load(open(os.path.join(d, "run.json"))), json.load(open(a))
    c, pf, w = A["coordination"], A["pf"], A["pf_weighted"]["fit_least_squares"]
    lv = {l["gap_below_d"]: l for l in c["by_gap"]["levels"]}
    return dict(mu=r["config"]["material"]["friction"], phi=A["packing_fraction"], z=c["mean"],
                znr=c["mean_without_rattlers"], z2=lv[0.01]["mean"], a_mle=pf["fit_mle"]["alpha"],
                b_mle=pf["fit_mle"]["beta"], k_w=w["k"], a_w=w["alpha"], b_w=w["beta"],
                peak_w=w["peak_f"], theta=A["angle"]["force"].get("fit_k") or float("nan"),
                steps=r["steps"], cpu=cpu)


def mean_sd(xs, f):
    xs = [x for x in xs if x == x]
    if not xs:
        return "—"
    return f % xs[0] if len(xs) == 1 else (f + " ± " + f) % (st.mean(xs), st.stdev(xs))


def line(zs, phis):
    mz, mp = st.mean(zs), st.mean(phis)
    b = sum((z - mz) * (p - mp) for z, p in zip(zs, phis)) / sum((z - mz) ** 2 for z in zs)
    r = st.correlation(zs, phis)
    return mp - b * mz, b, r


def main():
    groups = {}
    for d in sorted(glob.glob(os.path.join(sys.argv[1], "*-mu*-s*/"))):
        d = d.rstrip("/")
        m = re.match(r"(.*)-mu([\d.]+)-s\d+$", os.path.basename(d))
        v = m and reading(d, cpu_seconds(d))
        if v:
            groups.setdefault((m.group(1), v["mu"]), []).append(v)
    if len(sys.argv) > 2:
        for d in sorted(glob.glob(os.path.join(sys.argv[2], "runs/mindlin-deresiewicz/*/"))):
            v = reading(d.rstrip("/"), float("nan"))
            if v:
                groups.setdefault(("lattice", v["mu"]), []).append(v)
    print("| protocol | μ | n | " + " | ".join(c[0] for c in COLS) + " |")
    print("|---|---|---|" + "---|" * len(COLS))
    key = lambda kv: (kv[0][1], ORDER.index(kv[0][0]) if kv[0][0] in ORDER else 99)
    for (label, mu), vs in sorted(groups.items(), key=key):
        cells = [mean_sd([v[c[1]] for v in vs], c[2]) for c in COLS]
        print(f"| {label} | {mu:g} | {len(vs)} | " + " | ".join(cells) + " |")
    print()
    print("| μ | piles | φ range | z w/o rattlers range | φ = a + b z | r | φ at z_iso | z for the paper's φ | φ at the paper's z |")
    print("|---|---|---|---|---|---|---|---|---|")
    for mu in sorted({k[1] for k in groups}):
        vs = [v for k, g in groups.items() if k[1] == mu for v in g]
        zs, ps = [v["znr"] for v in vs], [v["phi"] for v in vs]
        a, b, r = line(zs, ps)
        ziso = 3.0 if mu > 0 else 4.0
        pp, pz = PAPER.get(mu, (None, None))
        need = f"{(pp - a) / b:.2f} (paper φ {pp})" if pp else "—"
        at = f"{a + b * pz:.3f} (paper z {pz})" if pz else "—"
        print(f"| {mu:g} | {len(vs)} | {min(ps):.3f}–{max(ps):.3f} | {min(zs):.2f}–{max(zs):.2f} | "
              f"{a:.3f} + {b:.4f} z | {r:.2f} | {a + b * ziso:.3f} (z = {ziso:g}) | {need} | {at} |")


if __name__ == "__main__":
    main()
