#!/usr/bin/env python3
"""Writes the configurations of the arrest-damping study (docs/protocols.md) into DIR.

Usage: forcechain config default > default.toml; python3 configs.py default.toml DIR
Each pile is the paper's pile at 3000 grains (width 0.125 m, as `forcechain paper --grains
3000` makes it), deposited by the lattice or the gas protocol, settled either undamped or
with Cundall local damping γ = 0.2 switched on only once the pile has arrested at
`arrest_kinetic` = 10⁻¹ … 10⁻⁵ m g d. One file PROTOCOL-LABEL-muMU-sSEED.toml per pile,
μ ∈ {0, 0.3, 0.75}, seeds 1–3. Standard library only.
"""
import re
import sys

THRESHOLDS = ["1e-1", "1e-2", "1e-3", "1e-4", "1e-5"]
PROTOCOLS = {"lattice": "", "gas": '\n[deposit]\nprotocol = "gas"\n'}


def settle(label: str) -> str:
    if label == "undamped":
        return ""
    k = label.split("-", 1)[1]
    return f'\n[settle]\nlocal_damping = 0.2\ndamping_start = "arrest"\narrest_kinetic = {k}\n'


def pile(default: str, mu: str, seed: int, extra: str) -> str:
    # the default configuration's own [settle] table (if any) is replaced by the label's
    t = re.sub(r"^\[settle\][^\[]*", "", default, flags=re.M)
    t = re.sub(r"^count = 12000 ", "count = 3000 ", t, flags=re.M)
    t = re.sub(r"^width = 0.25 ", "width = 0.125 ", t, flags=re.M)
    t = re.sub(r"^friction = 0.5 ", f"friction = {mu} ", t, flags=re.M)
    t = re.sub(r"^seed = 1 ", f"seed = {seed} ", t, flags=re.M)
    return t + extra


def main() -> None:
    default, out = open(sys.argv[1]).read(), sys.argv[2]
    for proto, deposit in PROTOCOLS.items():
        for label in ["undamped"] + [f"arrest-{k}" for k in THRESHOLDS]:
            for mu in ["0.0", "0.3", "0.75"]:
                for seed in (1, 2, 3):
                    name = f"{out}/{proto}-{label}-mu{mu}-s{seed}.toml"
                    with open(name, "w") as f:
                        f.write(pile(default, mu, seed, deposit + settle(label)))


if __name__ == "__main__":
    main()
