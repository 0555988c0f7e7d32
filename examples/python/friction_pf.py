#!/usr/bin/env python3
"""Two small piles, frictionless (μ = 0) and rough (μ = 0.75): settle them with forcechain,
analyse them, and draw P(f) with its Gamma MLE fit into one PNG (matplotlib, Agg).

    pip install ./crates/python matplotlib
    python examples/python/friction_pf.py -o pf-example          # ~300 grains per pile
    python examples/python/friction_pf.py -o pf-big --grains 3000

Writes OUT/mu0/, OUT/mu0.75/ (run directories), OUT/*/analysis/ and OUT/pf.png.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import forcechain  # noqa: E402


def pile(mu: float, grains: int, out: Path, threads):
    """Settles a pile of `grains` grains at friction `mu`, 20 grains per row, and analyses it."""
    cfg = forcechain.default_config()
    cfg["grains"]["count"] = grains
    cfg["domain"]["width"] = 20 * cfg["grains"]["diameter"]
    cfg["material"]["friction"] = mu
    last = {}
    run = forcechain.run(cfg, out / f"mu{mu:g}", threads=threads, progress=last.update)
    print(f"μ = {mu:g}: {run.record['stop_reason']} after {run.record['steps']} steps "
          f"({run.record['wall_time_s']:.1f} s wall), {run.record['contacts']} contacts")
    return run, forcechain.analyze(run, out / f"mu{mu:g}" / "analysis", no_figures=True, bins=15)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", type=Path, default=Path("pf-example"))
    ap.add_argument("--grains", type=int, default=300)
    ap.add_argument("--threads", type=int, default=None)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=120)
    for mu, color in [(0.0, "tab:blue"), (0.75, "tab:red")]:
        _, a = pile(mu, args.grains, args.out, args.threads)
        h, fit = a["pf"]["histogram"], a["pf"]["fit_mle"]
        ax.plot(h["f_center"], h["p"], "o", color=color, label=f"μ = {mu:g}")
        f = np.linspace(0.01, h["f_hi"][-1], 200)
        ax.plot(f, fit["k"] * f ** fit["alpha"] * np.exp(-fit["beta"] * f), "-", color=color,
                label=f"Gamma MLE: α = {fit['alpha']:.2f}, β = {fit['beta']:.2f}")
    ax.set_xlabel("f = |F| / ⟨|F|⟩")
    ax.set_ylabel("P(f)")
    ax.set_title(f"Force distribution, {args.grains} grains per pile")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = args.out / "pf.png"
    fig.savefig(png)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
