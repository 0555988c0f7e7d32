#!/usr/bin/env python3
"""The tables of docs/protocols.md's arrest-damping study from the piles of run.sh.

Usage: python3 table.py STUDY_DIR
STUDY_DIR holds PROTOCOL-LABEL-muMU-sSEED/ (run.json, analysis/analysis.json) and their .time
files. Prints, per protocol and μ, one row per label (undamped, arrest-1e-1 … arrest-1e-5):
every statistic as mean ± sample sd over the seeds, the steps to static, their ratio to the
undamped steps, and the statistics whose mean lies more than 2 sd of the undamped seeds
from the undamped mean. Then, per threshold, whether every
statistic of every (protocol, μ) stays within that band. Standard library only.
"""
import glob
import json
import math
import os
import re
import statistics as st
import sys

LABELS = ["undamped", "arrest-1e-1", "arrest-1e-2", "arrest-1e-3", "arrest-1e-4", "arrest-1e-5"]
STATS = [("φ", "phi", "%.4f"), ("z", "z", "%.3f"), ("z w/o r.", "znr", "%.3f"),
         ("z gap<1e-3", "z3", "%.3f"), ("z gap<1e-2", "z2", "%.3f"),
         ("MLE α", "a_mle", "%.3f"), ("MLE β", "b_mle", "%.3f"),
         ("fw LS k", "k_w", "%.3f"), ("fw LS α", "a_w", "%.3f"), ("fw LS β", "b_w", "%.3f"),
         ("fw MLE α", "a_wm", "%.3f"), ("fw MLE β", "b_wm", "%.3f"),
         ("θ k (rad)", "theta", "%.4f"), ("θ(8) free", "t8", "%.1f")]


def reading(d):
    a = os.path.join(d, "analysis", "analysis.json")
    if not os.path.exists(a):
        return None
    r, A = json.load(open(os.path.join(d, "run.json"))), json.load(open(a))
    c, pf, pw = A["coordination"], A["pf"], A["pf_weighted"]
    lv = {l["gap_below_d"]: l for l in c["by_gap"]["levels"]}
    fr = A["angle"]["branch"].get("fits", {}).get("free_intercept", {})
    cpu = 0.0
    for line in open(d + ".time"):
        m = re.search(r"([\d.]+) s wall ([\d.]+) s user", line)
        cpu += float(m.group(2)) if m else 0.0
    return dict(mu=r["config"]["material"]["friction"], phi=A["packing_fraction"], z=c["mean"],
                znr=c["mean_without_rattlers"], z3=lv[0.001]["mean"], z2=lv[0.01]["mean"],
                a_mle=pf["fit_mle"]["alpha"], b_mle=pf["fit_mle"]["beta"],
                k_w=pw["fit_least_squares"]["k"], a_w=pw["fit_least_squares"]["alpha"],
                b_w=pw["fit_least_squares"]["beta"], a_wm=pw["fit_mle"]["alpha"],
                b_wm=pw["fit_mle"]["beta"], theta=A["angle"]["branch"].get("fit_k", math.nan),
                t8=fr.get("theta_at_8_deg", math.nan), steps=r["steps"], cpu=cpu,
                static=r["static_reached"])


def ms(xs):
    xs = [x for x in xs if x == x]
    if not xs:
        return math.nan, math.nan
    return st.mean(xs), (st.stdev(xs) if len(xs) > 1 else math.nan)


def main():
    groups = {}
    for d in sorted(glob.glob(os.path.join(sys.argv[1], "*-mu*-s*/"))):
        d = d.rstrip("/")
        m = re.match(r"(lattice|gas)-(.*)-mu([\d.]+)-s\d+$", os.path.basename(d))
        v = m and reading(d)
        if v:
            groups.setdefault((m.group(1), m.group(2), v["mu"]), []).append(v)
    ok = {}  # (protocol, label) -> [bool per μ]
    for proto in ["lattice", "gas"]:
        for mu in sorted({k[2] for k in groups if k[0] == proto}):
            base = groups.get((proto, "undamped", mu))
            print(f"\n#### {proto}, μ = {mu:g}\n")
            print("| settling | n | " + " | ".join(s[0] for s in STATS) +
                  " | steps | steps / undamped | CPU s | beyond 2 sd |")
            print("|---|---|" + "---|" * (len(STATS) + 4))
            for label in LABELS:
                vs = groups.get((proto, label, mu))
                if not vs:
                    continue
                cells, off = [], []
                for name, k, f in STATS:
                    m, sd = ms([v[k] for v in vs])
                    cells.append((f % m) + ("" if sd != sd else " ± " + (f % sd)))
                    if base and label != "undamped":
                        bm, bsd = ms([v[k] for v in base])
                        band = 2 * (bsd if bsd == bsd else 0.0)
                        if abs(m - bm) > band:
                            off.append(name)
                steps = st.mean(v["steps"] for v in vs)
                ratio = steps / st.mean(v["steps"] for v in base) if base else math.nan
                cpu = st.mean(v["cpu"] for v in vs)
                nstatic = sum(v["static"] for v in vs)
                flag = "—" if label == "undamped" else (", ".join(off) or "none")
                if base and label != "undamped" and len(vs) == len(base):
                    ok.setdefault((proto, label), []).append(not off)
                print(f"| {label} | {len(vs)}{'' if nstatic == len(vs) else ' (' + str(nstatic) + ' static)'} | "
                      + " | ".join(cells) + f" | {steps:.0f} | {ratio:.3f} | {cpu:.0f} | {flag} |")
    print("\n| protocol | threshold | every statistic within 2 sd at every μ run |")
    print("|---|---|---|")
    for (proto, label), v in sorted(ok.items()):
        print(f"| {proto} | {label} | {'yes' if all(v) else 'no'} ({sum(v)} of {len(v)} μ) |")


if __name__ == "__main__":
    main()
