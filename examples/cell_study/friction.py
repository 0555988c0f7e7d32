#!/usr/bin/env python3
"""Study b of docs/cells.md: frictional jamming, φ_c(μ) and z_c(μ), in the bidisperse cell of
jamming.py at one low pressure, three seeds each.

Usage: python3 friction.py OUT [--grains N] [--pressure 1e-5] [--frictions 0,0.1,...]
           [--seeds 1,2,3] [--figure FIGURE.svg]

Each run is jamming.py's cell with `material.friction = μ`. Read per run: φ and z (run.json's
cell), z without rattlers (fewer than 3 contacts, and fewer than 2, removed iteratively), and
n_m = 2 C_m / N', C_m the contacts between non-rattlers (< 2 rule) mobilised to
|F_t| ≥ 0.99 μ F_n (Mindlin–Deresiewicz reaches μ F_n only asymptotically, so the `sliding`
flag alone counts almost none), N' the non-rattlers: generalised isostaticity reads
z = 3 + n_m. The < 3 rule is the frictionless one (d + 1 in 2D); in a frictional packing
near z = 3 it removes every grain, so it is shown for μ = 0 only.
Standard library only; FORCECHAIN is the binary.
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from jamming import BIN, D, E, config  # noqa: E402
from studyplot import mean_sd, svg_panels  # noqa: E402


def network(run, min_contacts, mu=0.0, mobilised=0.99):
    """z, n_m and the rattler fraction over the grains left after removing those with fewer
    than `min_contacts`; n_m counts contacts with |F_t| ≥ `mobilised` μ F_n."""
    with open(os.path.join(run, "grains.csv")) as f:
        n = sum(1 for _ in f) - 1
    with open(os.path.join(run, "contacts.csv")) as f:
        head = f.readline().strip().split(",")
        i, j, fn, ft = head.index("i"), head.index("j"), head.index("fn"), head.index("ft")
        rows = [l.strip().split(",") for l in f]
    pairs = [(int(r[i]), int(r[j]), mu > 0 and abs(float(r[ft])) >= mobilised * mu * float(r[fn]))
             for r in rows if int(r[j]) >= 0]
    alive = [True] * n
    while True:
        z = [0] * n
        for a, b, _ in pairs:
            if alive[a] and alive[b]:
                z[a] += 1
                z[b] += 1
        drop = [k for k in range(n) if alive[k] and z[k] < min_contacts]
        if not drop:
            break
        for k in drop:
            alive[k] = False
    m = sum(alive) or 1
    slid = sum(1 for a, b, sl in pairs if sl and alive[a] and alive[b])
    return sum(z[k] for k in range(n) if alive[k]) / m, 2 * slid / m, 1 - m / n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--grains", type=int, default=1000)
    ap.add_argument("--pressure", type=float, default=1e-5)
    ap.add_argument("--frictions", default="0,0.1,0.15,0.3,0.45,0.75,1.0")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--figure")
    a = ap.parse_args()
    mus = [float(x) for x in a.frictions.split(",")]
    seeds = [int(x) for x in a.seeds.split(",")]
    rows = {}
    for mu in mus:
        for seed in seeds:
            run = os.path.join(a.out, f"n{a.grains}_s{seed}_p{a.pressure:g}_mu{mu:g}")
            if not os.path.exists(os.path.join(run, "run.json")):
                os.makedirs(a.out, exist_ok=True)
                cfg = run + ".toml"
                with open(cfg, "w") as f:
                    f.write(config(a.grains, seed, a.pressure).replace(
                        "friction = 0.0", f"friction = {mu}"))
                subprocess.run([BIN, "run", cfg, "-o", run, "--quiet"], check=True)
            r = json.load(open(os.path.join(run, "run.json")))
            z3, _, rat3 = network(run, 3)
            z2, nm, rat2 = network(run, 2, mu)
            rows[(mu, seed)] = dict(phi=r["cell"]["phi"], z=r["cell"]["z"], z3=z3, z2=z2, nm=nm,
                                    rat2=rat2, rat3=rat3, stop=r["stop_reason"])
    print(f"N = {a.grains}, p/(E d) = {a.pressure:g}, seeds {seeds}; mean ± sd over seeds")
    print("| μ | φ | z (all) | z w/o rattlers (< 3) | z w/o rattlers (< 2) | n_m (0.99) | 3 + n_m | "
          "rattlers (< 2) | static |")
    print("|---|---|---|---|---|---|---|---|---|")
    for mu in mus:
        v = [rows[(mu, s)] for s in seeds]
        print(f"| {mu:g} | {mean_sd([x['phi'] for x in v], '%.4f')} | "
              f"{mean_sd([x['z'] for x in v], '%.2f')} | "
              f"{mean_sd([x['z3'] for x in v], '%.2f') if mu == 0 else '—'} | "
              f"{mean_sd([x['z2'] for x in v], '%.2f')} | {mean_sd([x['nm'] for x in v], '%.2f')} | "
              f"{mean_sd([3 + x['nm'] for x in v], '%.2f')} | "
              f"{mean_sd([100 * x['rat2'] for x in v], '%.1f')} % | "
              f"{sum(x['stop'] == 'static' for x in v)}/{len(v)} |")
    json.dump({f"{m:g}_{s}": v for (m, s), v in rows.items()},
              open(os.path.join(a.out, "friction.json"), "w"), indent=1)
    if a.figure:
        def series(key):
            out = []
            for mu in mus:
                v = [rows[(mu, s)][key] for s in seeds]
                m = sum(v) / len(v)
                sd = math.sqrt(sum((x - m) ** 2 for x in v) / max(len(v) - 1, 1))
                out.append((mu, m, sd))
            return out
        svg = svg_panels([
            dict(label="φ_c", xlabel="μ", series=[("", series("phi"))]),
            dict(label="z without rattlers (fewer than 2 contacts)", xlabel="μ", series=[("", series("z2"))]),
        ], f"frictional jamming, bidisperse cell, N = {a.grains}, p/(E d) = {a.pressure:g}")
        open(a.figure, "w").write(svg)


if __name__ == "__main__":
    main()
