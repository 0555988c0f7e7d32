"""Study c of docs/flows.md: the arch that clogs an outlet opened under a settled pile,
against the outlet width D.

    python3 examples/flow_study/arches.py BIN OUT [--grains N] [--width-d W]
        [--outlets 2.5,3,3.5,4] [--seeds 10] [--jobs J] [--svg FILE]

Per seed: N grains of the paper's sand (mu = 0.5) settle on a floor segment W d wide between
side walls; then a loading run (--from) cuts an outlet of D d into the floor (two segments
lying on the pile's), runs to the first clog (time.stop = "clog", clog_time 0.1 s, at most
2 s), and `forcechain analyze` finds the arch. Per outlet: the runs that clogged, the grains
per arch, the inner angles (and the share above 180 degrees, bent the wrong way), and the
share of the arch's links with f > 1. Writes OUT/arches.json and prints the table. Standard
library only."""
import argparse
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from studyplot import svg_panels  # noqa: E402

D = 2.5e-3


def walls(w, gap):
    if gap is None:
        return f"[[wall]]\nfrom = [0.0, 0.0]\nto = [{w}, 0.0]\n"
    l, r = 0.5 * (w - gap), 0.5 * (w + gap)
    return (f"[[wall]]\nfrom = [0.0, 0.0]\nto = [{l}, 0.0]\n\n"
            f"[[wall]]\nfrom = [{r}, 0.0]\nto = [{w}, 0.0]\n")


def head(grains, w, seed):
    return (f"[grains]\ncount = {grains}\nseed = {seed}\n\n[material]\nfriction = 0.5\n\n"
            f"[domain]\nwidth = {w}\nfloor = \"none\"\nsides = \"walls\"\n\n")


def sh(args):
    subprocess.run(args, check=True)


def one(bin_, out, grains, width_d, outlets, seed):
    w = width_d * D
    d = os.path.join(out, f"seed{seed}")
    os.makedirs(d, exist_ok=True)
    pile = os.path.join(d, "pile")
    if not os.path.exists(os.path.join(pile, "run.json")):
        with open(os.path.join(d, "pile.toml"), "w") as f:
            f.write(head(grains, w, seed) + walls(w, None) + "\n[time]\nmax_time = 5.0\n")
        sh([bin_, "run", os.path.join(d, "pile.toml"), "-o", pile, "--quiet", "--threads", "1"])
    res = {}
    for D_ in outlets:
        run = os.path.join(d, f"D{D_:g}")
        if not os.path.exists(os.path.join(run, "run.json")):
            cfg = os.path.join(d, f"open{D_:g}.toml")
            with open(cfg, "w") as f:
                f.write(head(grains, w, seed) + walls(w, D_ * D)
                        + f"\n[outflow]\nbelow = {-3 * D}\nclog_time = 0.1\n"
                        + "\n[time]\nstop = \"clog\"\nmax_time = 2.0\n")
            sh([bin_, "run", cfg, "-o", run, "--quiet", "--threads", "1", "--from", pile])
            sh([bin_, "analyze", run, "-o", os.path.join(run, "analysis"), "--quiet",
                "--no-figures"])
        with open(os.path.join(run, "run.json")) as f:
            rec = json.load(f)
        with open(os.path.join(run, "analysis", "analysis.json")) as f:
            an = json.load(f)
        arches = (an.get("arches") or {}).get("arches") or []
        res[D_] = dict(clogged=rec["stop_reason"] == "clog", exits=rec["outflow"]["exits"],
                       arch=arches[0] if arches else None)
    return res


def main():
    a = argparse.ArgumentParser()
    a.add_argument("bin")
    a.add_argument("out")
    a.add_argument("--grains", type=int, default=600)
    a.add_argument("--width-d", type=float, default=20.0)
    a.add_argument("--outlets", default="2.5,3,3.5,4")
    a.add_argument("--seeds", type=int, default=10)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--svg")
    o = a.parse_args()
    outlets = [float(x) for x in o.outlets.split(",")]
    with ThreadPoolExecutor(o.jobs) as ex:
        per_seed = list(ex.map(lambda s: one(o.bin, o.out, o.grains, o.width_d, outlets, s),
                               range(1, o.seeds + 1)))
    rows = []
    for D_ in outlets:
        got = [r[D_] for r in per_seed]
        arches = [g["arch"] for g in got if g["clogged"] and g["arch"]]
        sizes = [len(x["grains"]) for x in arches]
        angles = [t for x in arches for t in x["angles_deg"]]
        links = [f for x in arches for f in x["forces"]]

        def ms(v):
            if not v:
                return float("nan"), float("nan")
            m = sum(v) / len(v)
            return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1
                       else 0.0)
        rows.append(dict(
            outlet_d=D_, runs=len(got), clogged=sum(g["clogged"] for g in got),
            with_arch=len(arches), exits=ms([g["exits"] for g in got if g["clogged"]]),
            grains=ms(sizes), span_d=ms([x["span_d"] for x in arches]), angle=ms(angles),
            above_180=sum(1 for t in angles if t > 180) / len(angles) if angles else float("nan"),
            strong_links=sum(1 for f in links if f > 1) / len(links) if links else float("nan"),
            sizes=sizes))
    with open(os.path.join(o.out, "arches.json"), "w") as f:
        json.dump(dict(grains=o.grains, width_d=o.width_d, seeds=o.seeds, rows=rows), f,
                  indent=1)
    print("| D/d | clogged | with an arch | exits before | grains per arch | span (d) "
          "| inner angle (deg) | angles > 180 | links f > 1 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['outlet_d']:g} | {r['clogged']} of {r['runs']} | {r['with_arch']} "
              f"| {r['exits'][0]:.0f} ± {r['exits'][1]:.0f} "
              f"| {r['grains'][0]:.1f} ± {r['grains'][1]:.1f} "
              f"| {r['span_d'][0]:.1f} ± {r['span_d'][1]:.1f} "
              f"| {r['angle'][0]:.0f} ± {r['angle'][1]:.0f} | {r['above_180']:.2f} "
              f"| {r['strong_links']:.2f} |")
    if o.svg:
        pts = [(r["outlet_d"], r["grains"][0], r["grains"][1]) for r in rows if r["with_arch"]]
        with open(o.svg, "w") as f:
            f.write(svg_panels([dict(label="grains per arch", xlabel="D/d",
                                     series=[("mean ± sd", pts)])],
                               "the arch that clogs an outlet opened under a settled pile"))


if __name__ == "__main__":
    main()
