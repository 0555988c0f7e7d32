#!/usr/bin/env python3
"""docs/results.md's tables from one or more `forcechain paper` directories.

Usage: python3 table.py DIR [DIR…]
Each DIR's summary.json gives its ensembles (mean ± sample sd over seeds per μ); a μ present
in several DIRs is taken from the one with the most seeds. Prints (1) the paper's sixteen
numbers at μ = 0 and 0.75 under each reading family, beside the paper's values, (2) every μ's
φ, z and force-weighted fit with its steps to static, and (3) each DIR's headline counts.
Standard library only.
"""
import json
import math
import sys

PAPER = {  # quantity: (μ = 0, μ = 0.75)
    "φ": (0.82, 0.74), "z mean": (5.2, 3.8), "z peak": (6.0, 4.0), "P(f) peak": (1.1, 1.1),
    "k": (1.859, 0.689), "α": (1.590, 0.861), "β": (1.498, 0.794),
    "θ(0) °": (None, 45.0), "θ(8) °": (None, 26.0),
}
COMMON = {"φ": "packing_fraction", "z mean": "coordination_mean", "z peak": "coordination_peak",
          "θ(0) °": "theta_branch_free_0_deg", "θ(8) °": "theta_branch_free_8_deg"}
FAMILIES = [  # (name, peak, k, α, β): the keys of comparison.rs's families
    ("number density, LS", "pf_ls_mode", "k", "alpha", "beta"),
    ("number density, MLE", "pf_mle_mode", "k_mle", "alpha_mle", "beta_mle"),
    ("force-weighted, LS", "pf_weighted_peak_f", "pf_weighted_k", "pf_weighted_alpha", "pf_weighted_beta"),
    ("force-weighted, MLE", "pf_weighted_mle_mode", "pf_weighted_k_mle", "pf_weighted_alpha_mle",
     "pf_weighted_beta_mle"),
    ("per-grain w, LS", "pw_ls_mode", "pw_k", "pw_alpha", "pw_beta"),
]


def cell(e, key, f="%.3f"):
    m = e["mean"].get(key)
    if m is None:
        return "—"
    sd = e["sd"].get(key)
    return f % m if sd is None or (isinstance(sd, float) and math.isnan(sd)) else (f + " ± " + f) % (m, sd)


def main():
    ens, runs, heads = {}, {}, []
    for d in sys.argv[1:]:
        s = json.load(open(f"{d}/summary.json"))
        heads.append((d, s.get("headline")))
        for e in s["ensembles"]:
            if e["mu"] not in ens or e["n_seeds"] > ens[e["mu"]]["n_seeds"]:
                ens[e["mu"]] = e
                runs[e["mu"]] = [r for r in s["runs"] if r["mu"] == e["mu"]]
    print("| number | μ | paper | " + " | ".join(f[0] for f in FAMILIES) + " |")
    print("|---|---|---|" + "---|" * len(FAMILIES))
    for q, (p0, p75) in PAPER.items():
        for mu, p in ((0.0, p0), (0.75, p75)):
            if p is None or mu not in ens:
                continue
            e = ens[mu]
            if q in COMMON:
                row = [cell(e, COMMON[q])] + ["(same)"] * (len(FAMILIES) - 1)
            else:
                i = {"P(f) peak": 1, "k": 2, "α": 3, "β": 4}[q]
                row = [cell(e, f[i]) for f in FAMILIES]
            print(f"| {q} | {mu:g} ({e['n_seeds']} seeds) | {p:g} | " + " | ".join(row) + " |")
    print()
    print("| μ | seeds | φ | z | z w/o rattlers | force-weighted LS k, α, β | θ(8) free ° | steps to static |")
    print("|---|---|---|---|---|---|---|---|")
    for mu in sorted(ens):
        e = ens[mu]
        steps = [r["run"]["steps"] for r in runs[mu]]
        print(f"| {mu:g} | {e['n_seeds']} | {cell(e, 'packing_fraction', '%.4f')} | {cell(e, 'coordination_mean')} | "
              f"{cell(e, 'coordination_mean_without_rattlers')} | {cell(e, 'pf_weighted_k')}, "
              f"{cell(e, 'pf_weighted_alpha')}, {cell(e, 'pf_weighted_beta')} | "
              f"{cell(e, 'theta_branch_free_8_deg', '%.1f')} | {', '.join(map(str, steps))} |")
    for d, h in heads:
        if not h:
            continue
        print(f"\n{d}: " + "; ".join(f"{f['family']} {f['agree']} of {f['of']}" for f in h["families"])
              + f"; best {h['best_family']}; any reading {h['any_reading']['agree']} of "
              f"{h['any_reading']['of']} ({h['any_reading']['readings_tried']} readings tried)")


if __name__ == "__main__":
    main()
