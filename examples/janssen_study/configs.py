#!/usr/bin/env python3
"""Writes the configurations of the Janssen silo study (docs/loading.md) into DIR.

Usage: python3 configs.py DIR
A silo 30 d wide (W = 0.075 m) between two frictional side walls, μ_w = μ, on a floor that
is a [[wall]] (so that a loading run can lower it), 1512 grains from the jittered lattice,
μ ∈ {0.3, 0.75}, seeds 1–3. Per (μ, seed), files NAME-muMU-sSEED.toml:

  pile      settled as `paper` settles: undamped to the arrest, Cundall γ = 0.2, undamped
  undamped  settled undamped to static (Tsuji damping only), as LAMMPS settles it
  start     the lattice at t = 0 (one step), for export-lammps
  lower     --from pile: the floor moves down at 5 mm/s for 25 ms (0.05 d)
  after     --from lower: the floor at rest where it stopped (run.sh writes its y from
            lower's drivers.csv into after-*.toml.in), Cundall γ = 0.2 from the release,
            then undamped to static
  after-undamped  the same, undamped to static

Standard library only.
"""
import os
import sys

D = 2.5e-3
W = 30 * D
N = 1512
DROP = 0.05 * D          # the floor's drop (m)
SPEED = 5e-3             # its speed (m/s)


def base(mu: float, seed: int, floor: str, settle: str, time: str) -> str:
    return f"""# Janssen silo study (examples/janssen_study), mu = {mu}, seed {seed}
[grains]
count = {N}
seed = {seed}
[material]
friction = {mu}
[domain]
width = {W}
sides = "walls"
floor = "none"
[side_walls]
friction = {mu}
{settle}[time]
{time}
[[wall]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
friction = {mu}
{floor}"""


def main() -> None:
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    damped = '[settle]\nlocal_damping = 0.2\ndamping_start = "arrest"\n'
    static = 'max_time = 10.0\nstop = "static"'
    for mu in (0.3, 0.75):
        for seed in (1, 2, 3):
            tag = f"mu{mu}-s{seed}"
            files = {
                "pile": base(mu, seed, "", damped, static),
                "undamped": base(mu, seed, "", "", static),
                "start": base(mu, seed, "", "", 'max_time = 1e-9\nstop = "max_time"'),
                "lower": base(mu, seed, f'motion = "velocity"\nvelocity = [0.0, {-SPEED}]\n', "",
                              f'max_time = {DROP / SPEED}\nstop = "max_time"'),
            }
            release = damped.replace('"arrest"', '"release"')
            after = {"after": release, "after-undamped": ""}
            for name, settle in after.items():
                files[name] = base(mu, seed, "", settle, static).replace(
                    "point = [0.0, 0.0]", "point = [0.0, @FLOOR_Y@]")
            for name, text in files.items():
                ext = ".toml.in" if name.startswith("after") else ".toml"
                with open(os.path.join(out, f"{name}-{tag}{ext}"), "w") as f:
                    f.write(text)


if __name__ == "__main__":
    main()
