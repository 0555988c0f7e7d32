"""The key figure of docs/flows.md: the grains and contacts within a few diameters of a
silo's outlet, the arch `analyze` found outlined in blue, the floor segments in grey.

    python3 examples/flow_study/arch_figure.py RUN_DIR ANALYSIS_DIR OUT.svg [--around 8]

RUN_DIR is a clogged run (grains.csv, contacts.csv, run.json), ANALYSIS_DIR its
`forcechain analyze` output (analysis.json with `arches`). Standard library only."""
import argparse
import csv
import json
import os


def main():
    a = argparse.ArgumentParser()
    a.add_argument("run")
    a.add_argument("analysis")
    a.add_argument("svg")
    a.add_argument("--around", type=float, default=8.0, help="half-width shown, in d")
    o = a.parse_args()
    an = json.load(open(os.path.join(o.analysis, "analysis.json")))
    run = json.load(open(os.path.join(o.run, "run.json")))
    arches = an.get("arches")
    if not arches:
        raise SystemExit(f"{o.analysis}: analysis.json has no arches (no outlet between segments)")
    out = arches["outlet"]
    arch = set(arches["arches"][0]["grains"]) if arches["arches"] else set()
    with open(os.path.join(o.run, "grains.csv")) as f:
        grains = [(float(r["x"]), float(r["y"]), float(r["radius"])) for r in csv.DictReader(f)]
    d = 2 * sum(g[2] for g in grains) / len(grains)
    cx = 0.5 * (out["left_m"][0] + out["right_m"][0])
    y0 = min(out["left_m"][1], out["right_m"][1])
    x_lo, x_hi = cx - o.around * d, cx + o.around * d
    y_lo, y_hi = y0 - 2 * d, y0 + 1.2 * o.around * d
    px = 600 / (x_hi - x_lo)
    W, H = 600, int((y_hi - y_lo) * px)

    def sx(x):
        return (x - x_lo) * px

    def sy(y):
        return H - (y - y_lo) * px

    def inside(x, y):
        return x_lo - d < x < x_hi + d and y_lo - d < y < y_hi + d
    mean_f = an["mean_force_N"]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H + 24}" '
             f'font-family="sans-serif" font-size="12">',
             f'<text x="6" y="14">the {out["width_d"]:.0f} d outlet clogged: contacts by f '
             f'(width), the arch in blue ({len(arch)} grains)</text>',
             f'<defs><clipPath id="c"><rect width="{W}" height="{H}"/></clipPath></defs>',
             f'<g transform="translate(0,24)"><g clip-path="url(#c)">']
    for w in run["config"].get("walls", []):
        if "to" in w:
            (x1, y1), (x2, y2) = w["point"], w["to"]
            parts.append(f'<line x1="{sx(x1):.1f}" y1="{sy(y1):.1f}" x2="{sx(x2):.1f}" '
                         f'y2="{sy(y2):.1f}" stroke="#777" stroke-width="3"/>')
    for i, (x, y, r) in enumerate(grains):
        if inside(x, y):
            colour, width = ("#1f77b4", 2.5) if i in arch else ("#bbb", 0.8)
            parts.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="{r * px:.1f}" '
                         f'fill="none" stroke="{colour}" stroke-width="{width}"/>')
    with open(os.path.join(o.run, "contacts.csv")) as f:
        for c in csv.DictReader(f):
            j = int(c["j"])
            if j < 0:
                continue
            (xi, yi, _), (xj, yj, _) = grains[int(c["i"])], grains[j]
            if not (inside(xi, yi) and inside(xj, yj)) or abs(xj - xi) > 3 * d:
                continue
            f_ = (float(c["fn"]) ** 2 + float(c["ft"]) ** 2) ** 0.5 / mean_f
            parts.append(f'<line x1="{sx(xi):.1f}" y1="{sy(yi):.1f}" x2="{sx(xj):.1f}" '
                         f'y2="{sy(yj):.1f}" stroke="#000" stroke-width="{min(0.6 + f_, 6):.1f}"/>')
    parts.append("</g></g></svg>")
    with open(o.svg, "w") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
