"""Study a of docs/flows.md: the discharge rate of a flat-bottomed silo against its outlet
width D, refilled (outflow.reinsert) so that the column keeps its height, and Beverloo's 2D
form Q = C' (D - k d)^{3/2} fitted to it; then the same outlet at half the fill height.

    python3 examples/flow_study/discharge.py BIN OUT [--grains N] [--width-d W]
        [--outlets 4,6,...] [--seeds 1,2] [--time T] [--skip S] [--jobs J] [--svg FILE]

BIN is the forcechain binary, OUT a directory for the runs. Each run: N grains of the
paper's sand (d = 2.5 mm, mu = 0.5) in a silo W d wide between side walls, its floor two
segments at y = 0 with the outlet in the middle, grains leaving 3 d below and put back at
the top; run T s; the rate is the exits after S s over the time left, with its standard
error from four equal sub-windows. Writes OUT/discharge.json and prints the table.
Standard library only."""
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


def config(grains, width_d, outlet_d, seed, time):
    w = width_d * D
    l, r = 0.5 * (w - outlet_d * D), 0.5 * (w + outlet_d * D)
    return f"""
[grains]
count = {grains}
seed = {seed}

[material]
friction = 0.5

[domain]
width = {w}
floor = "none"
sides = "walls"

[[wall]]
from = [0.0, 0.0]
to = [{l}, 0.0]

[[wall]]
from = [{r}, 0.0]
to = [{w}, 0.0]

[outflow]
below = {-3 * D}
reinsert = true

[time]
stop = "max_time"
max_time = {time}
"""


def run(bin_, out, grains, width_d, outlet_d, seed, time):
    d = os.path.join(out, f"n{grains}-D{outlet_d:g}-s{seed}")
    os.makedirs(d, exist_ok=True)
    cfg = os.path.join(d, "silo.toml")
    with open(cfg, "w") as f:
        f.write(config(grains, width_d, outlet_d, seed, time))
    if not os.path.exists(os.path.join(d, "run", "run.json")):
        subprocess.run([bin_, "run", cfg, "-o", os.path.join(d, "run"), "--quiet",
                        "--threads", "1"], check=True)
    return os.path.join(d, "run")


def rate(run_dir, skip):
    """(Q, its standard error) in grains/s after `skip` s, from outflow.csv."""
    with open(os.path.join(run_dir, "run.json")) as f:
        t_end = json.load(f)["sim_time_s"]
    with open(os.path.join(run_dir, "outflow.csv")) as f:
        next(f)
        ts = [float(line.split(",")[0]) for line in f if line.strip()]
    ts = [t for t in ts if t >= skip]
    span = t_end - skip
    q = len(ts) / span
    parts = [sum(1 for t in ts if skip + k * span / 4 <= t < skip + (k + 1) * span / 4)
             / (span / 4) for k in range(4)]
    m = sum(parts) / 4
    se = math.sqrt(sum((p - m) ** 2 for p in parts) / 3 / 4)
    return q, se


def main():
    a = argparse.ArgumentParser()
    a.add_argument("bin")
    a.add_argument("out")
    a.add_argument("--grains", type=int, default=3000)
    a.add_argument("--width-d", type=float, default=60.0)
    a.add_argument("--outlets", default="4,6,8,10,12,14,16,20")
    a.add_argument("--seeds", default="1,2")
    a.add_argument("--time", type=float, default=1.5)
    a.add_argument("--skip", type=float, default=0.5)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--svg")
    o = a.parse_args()
    outlets = [float(x) for x in o.outlets.split(",")]
    seeds = [int(s) for s in o.seeds.split(",")]
    jobs = [(o.grains, D_, s) for D_ in outlets for s in seeds]
    # the fill-height check: the middle outlet at half the grains
    mid = outlets[len(outlets) // 2]
    jobs += [(o.grains // 2, mid, s) for s in seeds]
    with ThreadPoolExecutor(o.jobs) as ex:
        dirs = list(ex.map(lambda j: run(o.bin, o.out, j[0], o.width_d, j[1], j[2], o.time),
                           jobs))
    rows = []
    for (n, D_, s), d in zip(jobs, dirs):
        q, se = rate(d, o.skip)
        with open(os.path.join(d, "run.json")) as f:
            clogs = json.load(f)["outflow"]["clogs"]
        rows.append(dict(grains=n, outlet_d=D_, seed=s, rate=q, rate_se=se, clogs=clogs))

    def mean(n, D_):
        qs = [r["rate"] for r in rows if r["grains"] == n and r["outlet_d"] == D_]
        m = sum(qs) / len(qs)
        sd = math.sqrt(sum((q - m) ** 2 for q in qs) / (len(qs) - 1)) if len(qs) > 1 else 0.0
        return m, sd
    # Beverloo: Q^{2/3} = C'^{2/3} (D - k d), a line in D over the outlets that never clogged
    fit_ds = [D_ for D_ in outlets if all(r["clogs"] == 0 for r in rows
                                          if r["outlet_d"] == D_ and r["grains"] == o.grains)]
    xs = [D_ * D for D_ in fit_ds]
    ys = [mean(o.grains, D_)[0] ** (2 / 3) for D_ in fit_ds]
    fit = None
    if len(xs) >= 3:
        n = len(xs)
        mx, my = sum(xs) / n, sum(ys) / n
        sxx = sum((x - mx) ** 2 for x in xs)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
        icpt = my - slope * mx
        res = [y - (icpt + slope * x) for x, y in zip(xs, ys)]
        s2 = sum(e * e for e in res) / (n - 2)
        k = -icpt / slope / D
        # k's standard error by the delta method on (slope, intercept)
        var_s, var_i = s2 / sxx, s2 * (1 / n + mx * mx / sxx)
        cov = -mx * s2 / sxx
        dk_ds, dk_di = icpt / (slope * slope * D), -1 / (slope * D)
        k_se = math.sqrt(dk_ds ** 2 * var_s + dk_di ** 2 * var_i + 2 * dk_ds * dk_di * cov)
        c_prime = slope ** 1.5
        # dimensionless: Q (pi d^2/4) / (phi sqrt(g) (D - k d)^{3/2}), phi = 0.82 (the pile's)
        c2d = c_prime * math.pi * D * D / 4 / (0.82 * math.sqrt(9.8))
        r2 = 1 - sum(e * e for e in res) / sum((y - my) ** 2 for y in ys)
        fit = dict(outlets_d=fit_ds, k=k, k_se=k_se, c_prime=c_prime, c_2d=c2d, r2=r2)
    mq, sq = mean(o.grains, mid)
    hq, hs = mean(o.grains // 2, mid)
    out = dict(grains=o.grains, width_d=o.width_d, time=o.time, skip=o.skip, rows=rows,
               beverloo=fit, fill=dict(outlet_d=mid, full=[mq, sq], half=[hq, hs]))
    with open(os.path.join(o.out, "discharge.json"), "w") as f:
        json.dump(out, f, indent=1)
    print("| D/d | Q (grains/s) | clogs | Beverloo |")
    print("|---|---|---|---|")
    for D_ in outlets:
        m, sd = mean(o.grains, D_)
        cl = sum(r["clogs"] for r in rows if r["outlet_d"] == D_ and r["grains"] == o.grains)
        bev = (fit["c_prime"] * max(D_ * D - fit["k"] * D, 0) ** 1.5) if fit else float("nan")
        print(f"| {D_:g} | {m:.0f} ± {sd:.0f} | {cl} | {bev:.0f} |")
    if fit:
        print(f"Beverloo over D/d = {fit_ds}: k = {fit['k']:.2f} ± {fit['k_se']:.2f}, "
              f"C' = {fit['c_prime']:.4g} grains/s/m^1.5, C_2D = {fit['c_2d']:.3f}, "
              f"R^2 = {fit['r2']:.4f}")
    print(f"fill height: D = {mid:g} d, {o.grains} grains {mq:.0f} ± {sq:.0f}/s, "
          f"{o.grains // 2} grains {hq:.0f} ± {hs:.0f}/s")
    if o.svg:
        pts = [(D_, mean(o.grains, D_)[0], mean(o.grains, D_)[1]) for D_ in outlets]
        series = [("simulated", pts)]
        if fit:
            series.append(("Beverloo fit", [(D_, fit["c_prime"] * max(D_ * D - fit["k"] * D, 0)
                                             ** 1.5, 0.0) for D_ in outlets]))
        with open(o.svg, "w") as f:
            f.write(svg_panels([dict(label="Q (grains/s)", xlabel="D/d", series=series)],
                               "discharge rate of a refilled flat silo"))


if __name__ == "__main__":
    main()
