#!/usr/bin/env python3
"""Writes the configurations of the issue-14 protocol study (docs/protocols.md) into DIR.

Usage: forcechain config default > default.toml; python3 configs.py default.toml DIR
Each pile is the paper's pile at 3000 grains (width 0.125 m = 100 d·√(3000/12000)·…, as
`forcechain paper --grains 3000` makes it) with the keys of its label added; one file
LABEL-muMU-sSEED.toml per label, μ ∈ {0, 0.3, 0.75} and seed 1–3. Standard library only.
"""
import re
import sys

LABELS = {
    "g0.2": "\n[settle]\nlocal_damping = 0.2\n",
    "g0.7": "\n[settle]\nlocal_damping = 0.7\n",
    "rain": '\n[deposit]\nprotocol = "rain"\nrate = 16000.0\n',
    "rain-g0.2": '\n[deposit]\nprotocol = "rain"\nrate = 16000.0\n\n[settle]\nlocal_damping = 0.2\n',
    "rain8k-g0.2": '\n[deposit]\nprotocol = "rain"\nrate = 8000.0\n\n[settle]\nlocal_damping = 0.2\n',
    "gas": '\n[deposit]\nprotocol = "gas"\n',
    "rough-g0.2": "ROUGH\n[settle]\nlocal_damping = 0.2\n",
    "rainrough-g0.2": 'ROUGH\n[deposit]\nprotocol = "rain"\nrate = 16000.0\n\n[settle]\nlocal_damping = 0.2\n',
    "gasrough-g0.7": 'ROUGH\n[deposit]\nprotocol = "gas"\n\n[settle]\nlocal_damping = 0.7\n',
}


def pile(default: str, mu: str, seed: int, extra: str) -> str:
    t = re.sub(r"^count = 12000 ", "count = 3000 ", default, flags=re.M)
    t = re.sub(r"^width = 0.25 ", "width = 0.125 ", t, flags=re.M)
    t = re.sub(r"^friction = 0.5 ", f"friction = {mu} ", t, flags=re.M)
    t = re.sub(r"^seed = 1 ", f"seed = {seed} ", t, flags=re.M)
    if extra.startswith("ROUGH"):
        t = re.sub(r'^floor = "flat" ', 'floor = "rough" ', t, flags=re.M)
        extra = extra[len("ROUGH"):]
    return t + extra


def main() -> None:
    default, out = open(sys.argv[1]).read(), sys.argv[2]
    for label, extra in LABELS.items():
        for mu in ["0.0", "0.3", "0.75"]:
            for seed in (1, 2, 3):
                with open(f"{out}/{label}-mu{mu}-s{seed}.toml", "w") as f:
                    f.write(pile(default, mu, seed, extra))


if __name__ == "__main__":
    main()
