#!/usr/bin/env bash
# Runs the Janssen silo study (docs/loading.md) in DIR, two piles at a time with one thread
# each: per (mu, seed) the pile as paper settles it, the same pile undamped, the floor
# lowered by 0.05 d from the pile and the pile settled again on it (damped and undamped),
# each analysed; and, when LAMMPS (`lmp`) is installed, the lattice start exported and
# settled in LAMMPS to (KE_trans per grain) < 1e-7 m g d. Skips what is already done.
# Usage: python3 configs.py DIR && bash run.sh DIR [FORCECHAIN]
set -euo pipefail
dir=$1; export fc=${2:-forcechain}
cd "$dir"
one() {
  tag=$1
  run() { # NAME [--from DIR]
    local n=$1; shift
    [ -f "$n-$tag/run.json" ] && return 0
    "$fc" run "$n-$tag.toml" -o "$n-$tag" --threads 1 --quiet "$@"
    "$fc" analyze "$n-$tag" -o "$n-$tag/analysis" --no-figures -q
  }
  run pile
  run undamped
  run lower --from "pile-$tag"
  # the floor (wall 2) where the lowering left it: drivers.csv's last row of wall 2
  y=$(awk -F, '$2 == 2 { y = $5 } END { print y }' "lower-$tag/drivers.csv")
  for a in after after-undamped; do
    sed "s/@FLOOR_Y@/$y/" "$a-$tag.toml.in" > "$a-$tag.toml"
    run "$a" --from "lower-$tag"
  done
  if command -v lmp >/dev/null 2>&1 && [ ! -f "lmp-$tag/out.txt" ]; then
    run start
    "$fc" export-lammps "start-$tag" -o "lmp-$tag" > /dev/null
    (cd "lmp-$tag" && lmp -in in.forcechain -var nsteps 2000000 -var ketol 1e-7 -log none > out.tmp && mv out.tmp out.txt)
  fi
}
export -f one
for mu in 0.3 0.75; do for s in 1 2 3; do echo "mu$mu-s$s"; done; done | xargs -P 2 -I{} bash -c 'one {}'
