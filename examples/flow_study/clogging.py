"""Study b of docs/flows.md: avalanches between clogs of a refilled flat silo, each clog
blown open by the air jet (outflow.unclog = "jet"), against the outlet width D.

    python3 examples/flow_study/clogging.py BIN OUT [--grains N] [--width-d W]
        [--outlets 2.5,3,3.5,4] [--time T] [--jobs J] [--svg FILE]

Each run: N grains of the paper's sand (mu = 0.5) in a silo W d wide, the outlet in the
middle of its floor, grains put back at the top, a clog after 0.1 s without an exit, the
jet at its defaults; T s simulated. The first avalanche (the lattice's fall) is left out.
Per outlet: the avalanches, the mean size <s> and its standard error, the sd/mean ratio
(1 for an exponential), and the exponential's maximum-likelihood rate against the
survival function's tail. Writes OUT/clogging.json and prints the table. Standard library
only."""
import argparse
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from discharge import D, config  # noqa: E402
from studyplot import svg_panels  # noqa: E402


def run(bin_, out, grains, width_d, outlet_d, time):
    d = os.path.join(out, f"D{outlet_d:g}")
    os.makedirs(d, exist_ok=True)
    cfg = os.path.join(d, "silo.toml")
    text = config(grains, width_d, outlet_d, 1, time).replace(
        "reinsert = true", "reinsert = true\nclog_time = 0.1\nunclog = \"jet\"")
    with open(cfg, "w") as f:
        f.write(text)
    if not os.path.exists(os.path.join(d, "run", "run.json")):
        subprocess.run([bin_, "run", cfg, "-o", os.path.join(d, "run"), "--quiet",
                        "--threads", "1"], check=True)
    return os.path.join(d, "run")


def sizes(run_dir):
    with open(os.path.join(run_dir, "avalanches.csv")) as f:
        next(f)
        rows = [line.split(",") for line in f if line.strip()]
    return [int(r[2]) for r in rows][1:]


def main():
    a = argparse.ArgumentParser()
    a.add_argument("bin")
    a.add_argument("out")
    a.add_argument("--grains", type=int, default=600)
    a.add_argument("--width-d", type=float, default=20.0)
    a.add_argument("--outlets", default="2.5,3,3.5,4")
    a.add_argument("--time", type=float, default=30.0)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--svg")
    o = a.parse_args()
    outlets = [float(x) for x in o.outlets.split(",")]
    with ThreadPoolExecutor(o.jobs) as ex:
        dirs = list(ex.map(lambda D_: run(o.bin, o.out, o.grains, o.width_d, D_, o.time),
                           outlets))
    rows = []
    for D_, d in zip(outlets, dirs):
        s = sizes(d)
        n = len(s)
        m = sum(s) / n if n else float("nan")
        sd = math.sqrt(sum((x - m) ** 2 for x in s) / (n - 1)) if n > 1 else float("nan")
        # the survival function's tail: the fraction of avalanches larger than 2 <s>,
        # against exp(-2) for an exponential of that mean (its binomial sd beside it)
        tail = sum(1 for x in s if x > 2 * m) / n if n else float("nan")
        tail_sd = math.sqrt(math.exp(-2) * (1 - math.exp(-2)) / n) if n else float("nan")
        with open(os.path.join(d, "run.json")) as f:
            rec = json.load(f)["outflow"]
        rows.append(dict(outlet_d=D_, avalanches=n, mean=m, mean_se=sd / math.sqrt(n) if n else
                         float("nan"), sd=sd, tail_2mean=tail, tail_sd=tail_sd,
                         jets=rec.get("jets"), clogs=rec["clogs"], sizes=s))
    with open(os.path.join(o.out, "clogging.json"), "w") as f:
        json.dump(dict(grains=o.grains, width_d=o.width_d, time=o.time, rows=rows), f,
                  indent=1)
    print("| D/d | avalanches | <s> | sd/<s> | P(s > 2<s>) (exp: 0.135) | jets | clogs |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['outlet_d']:g} | {r['avalanches']} | {r['mean']:.1f} ± {r['mean_se']:.1f} "
              f"| {r['sd'] / r['mean']:.2f} | {r['tail_2mean']:.3f} ± {r['tail_sd']:.3f} "
              f"| {r['jets']} | {r['clogs']} |")
    # ln <s> against D^2 (Thomas & Durian's form) and against ln(D) (a power law)
    good = [r for r in rows if r["avalanches"] >= 3 and r["mean"] > 0]
    if len(good) >= 3:
        for name, xf in [("ln<s> vs (D/d)^2", lambda x: x * x), ("ln<s> vs ln(D/d)", math.log)]:
            xs = [xf(r["outlet_d"]) for r in good]
            ys = [math.log(r["mean"]) for r in good]
            n = len(xs)
            mx, my = sum(xs) / n, sum(ys) / n
            sxx = sum((x - mx) ** 2 for x in xs)
            b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
            res = [y - my - b * (x - mx) for x, y in zip(xs, ys)]
            r2 = 1 - sum(e * e for e in res) / sum((y - my) ** 2 for y in ys)
            print(f"{name}: slope {b:.3f}, R^2 = {r2:.4f}")
    if o.svg:
        pts = [(r["outlet_d"], r["mean"], r["mean_se"]) for r in rows if r["avalanches"]]
        with open(o.svg, "w") as f:
            f.write(svg_panels([dict(label="<s> (grains)", xlabel="D/d",
                                     series=[("mean avalanche", pts)])],
                               "avalanches between clogs, refilled silo with a jet"))


if __name__ == "__main__":
    main()
