#!/usr/bin/env python3
"""The tables of studies b and c in docs/contact-models.md, from the heaps of run.sh.

Usage: python3 table.py DIR [FIGURE.svg]
Prints, per (μ, μ_r), mean ± sample sd over the heaps of the angle of repose (the mean of
the two flanks), the flanks' difference, the height in d, the dip 1 − σ(centre)/σ_max and
the steps; then the dip of every heap at μ = 0.5, μ_r = 0.1 with its mean and standard
error, and the dip of their mean profile (the heaps' floor profiles averaged bin by bin
about the source): a single heap's dip takes σ_max over noisy bins and so is biased up,
the mean profile's much less. With FIGURE.svg, draws the angle against μ_r (μ = 0.5) and the
mean floor profile. Standard library only.
"""
import glob
import json
import os
import re
import statistics as st
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from studyplot import mean_sd, points, svg_panels  # noqa: E402


def main():
    groups = {}
    for d in sorted(glob.glob(os.path.join(sys.argv[1], "mu*-mur*-s*/"))):
        m = re.match(r"mu([\d.]+)-mur([\d.]+)-s(\d+)$", os.path.basename(d.rstrip("/")))
        a = os.path.join(d, "analysis", "analysis.json")
        if not (m and os.path.exists(a)):
            continue
        h = json.load(open(a))["heap"]
        r = json.load(open(os.path.join(d, "run.json")))
        dd = 2.0 * h["bin_m"] / 2.0
        groups.setdefault((float(m.group(1)), float(m.group(2))), []).append(dict(
            seed=int(m.group(3)), angle=h["repose_angle_deg"],
            profile={round(b["x_m"] / h["floor_bin_m"] - 0.5): b["load_N_per_m"]
                     for b in h["floor_profile"]},
            flanks=abs(h["repose_angle_left_deg"] - h["repose_angle_right_deg"]),
            height=h["height_m"] / dd, dip=h["dip"], steps=r["steps"],
            static=r["stop_reason"] == "static"))

    def ms(xs, f="%.2f"):
        return mean_sd(xs, f)

    print("| μ | μ_r | heaps | static | angle of repose (°) | \\|left − right\\| (°) | height (d) | dip | steps |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (mu, mur), vs in sorted(groups.items()):
        print(f"| {mu:g} | {mur:g} | {len(vs)} | {sum(v['static'] for v in vs)} | "
              f"{ms([v['angle'] for v in vs], '%.1f')} | {ms([v['flanks'] for v in vs], '%.1f')} | "
              f"{ms([v['height'] for v in vs], '%.1f')} | {ms([v['dip'] for v in vs])} | "
              f"{ms([v['steps'] for v in vs], '%.0f')} |")
    c = groups.get((0.5, 0.1), [])
    if c:
        dips = [v["dip"] for v in c]
        se = st.stdev(dips) / len(dips) ** 0.5 if len(dips) > 1 else float("nan")
        print()
        print("dips at μ = 0.5, μ_r = 0.1, by seed:",
              ", ".join(f"{v['seed']}: {v['dip']:.2f}" for v in sorted(c, key=lambda v: v["seed"])))
        print(f"mean {st.mean(dips):.3f}, sd {st.stdev(dips):.3f}, standard error {se:.3f}, "
              f"n = {len(dips)}")
        bins = sorted({k for v in c for k in v["profile"]})
        mean = {k: sum(v["profile"].get(k, 0.0) for v in c) / len(c) for k in bins}
        top = max(mean.values())
        centre = 0.5 * (mean.get(-1, 0.0) + mean.get(0, 0.0))
        print("mean profile (N/m) by bin of 4 d from the source:",
              ", ".join(f"{k}: {mean[k]:.2f}" for k in bins if mean[k] > 0.01))
        print(f"mean profile's dip {1 - centre / top:.3f}; its maximum in bin "
              f"{max(bins, key=lambda k: mean[k])}")
        if len(sys.argv) > 2:
            fb = 4.0  # the profile's bins, in d
            profile = [((k + 0.5) * fb, mean[k], 0.0) for k in bins if mean[k] > 0.01]
            panels = [dict(label="angle of repose (°)", xlabel="rolling friction μ_r (μ = 0.5)",
                           series=[("", points(groups, lambda g: g[1] if g[0] == 0.5 else None,
                                               "angle"))]),
                      dict(label="mean floor load (N/m), 12 heaps", xlabel="x − x_c (d)",
                           series=[("", profile)])]
            open(sys.argv[2], "w").write(
                svg_panels(panels, "Heaps of 400 grains from a point source, mean ± sd"))


if __name__ == "__main__":
    main()
