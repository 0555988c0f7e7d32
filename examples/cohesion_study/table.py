#!/usr/bin/env python3
"""The table of study d in docs/contact-models.md (cohesive piles), from the sweeps of run.sh.

Usage: python3 table.py DIR [FIGURE.svg]
DIR holds boBO/ (one `forcechain paper` directory per Bond number). Prints one row per Bond
number: mean ± sample sd over seeds of run.json's bond_number, φ, z, z without rattlers, the
share of contacts in tension (f_n < 0, from contacts.csv), the mean tension over the mean
|f_n| of the compressive contacts, and the steps to static. With FIGURE.svg, draws φ, z and
the tensile share against Bo (mean ± sd over seeds). Standard library only.
"""
import csv
import glob
import json
import math
import os
import statistics as st
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from studyplot import mean_sd, points, svg_panels  # noqa: E402

COLS = [("Bo", "bo", "%.3g"), ("φ", "phi", "%.3f"), ("z", "z", "%.2f"),
        ("z w/o rattlers", "znr", "%.2f"), ("tensile share", "ten", "%.3f"),
        ("⟨tension⟩/⟨compression⟩", "ratio", "%.3f"), ("steps", "steps", "%.0f")]


def reading(d):
    a = os.path.join(d, "analysis", "analysis.json")
    if not os.path.exists(a):
        return None
    r, A = json.load(open(os.path.join(d, "run.json"))), json.load(open(a))
    fns = [float(row["fn"]) for row in csv.DictReader(open(os.path.join(d, "contacts.csv")))
           if int(row["j"]) >= 0]
    ten = [-f for f in fns if f < 0]
    com = [f for f in fns if f > 0]
    c = A["coordination"]
    return dict(bo=r.get("bond_number", 0.0), phi=A["packing_fraction"], z=c["mean"],
                znr=c["mean_without_rattlers"], ten=len(ten) / max(len(fns), 1),
                ratio=(st.mean(ten) / st.mean(com)) if ten and com else 0.0, steps=r["steps"])


def main():
    groups = {}
    for d in sorted(glob.glob(os.path.join(sys.argv[1], "bo*", "runs", "*", "*", ""))):
        v = reading(d.rstrip("/"))
        if v:
            label = os.path.basename(os.path.dirname(os.path.dirname(os.path.dirname(d.rstrip("/")))))
            groups.setdefault(float(label[2:]), []).append(v)
    print("| Bo (nominal) | n | " + " | ".join(c[0] for c in COLS) + " |")
    print("|---|---|" + "---|" * len(COLS))
    for bo, vs in sorted(groups.items()):
        cells = [mean_sd([v[k] for v in vs], f) for _, k, f in COLS]
        print(f"| {bo:g} | {len(vs)} | " + " | ".join(cells) + " |")
    if len(sys.argv) > 2:
        # Bo on a log axis: 0 drawn at log10(Bo) = −1
        x = lambda bo: math.log10(bo) if bo > 0 else -1.0  # noqa: E731
        panels = [dict(label=label, xlabel="log10 Bo (Bo = 0 at −1)",
                       series=[("", points(groups, x, q))])
                  for q, label in [("phi", "packing fraction φ"), ("z", "mean coordination z"),
                                   ("ten", "share of contacts in tension")]]
        open(sys.argv[2], "w").write(
            svg_panels(panels, "Cohesive piles (DMT), μ = 0.5, mean ± sd over seeds", 300))


if __name__ == "__main__":
    main()
