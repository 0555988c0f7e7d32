#!/usr/bin/env bash
# Runs and analyses every configuration of DIR not yet done, two at a time with one thread
# each (the lattice piles first; per protocol the undamped piles, then the thresholds
# nearest the decision), recording wall and CPU seconds in NAME.time; an interrupted pile
# (SIGTERM, or the script stopped and started again) resumes from its checkpoint.
# Usage: bash run.sh DIR [FORCECHAIN]
set -euo pipefail
dir=$1; export fc=${2:-forcechain}
cd "$dir"
one() {
  j=${1%.toml}
  [ -f "$j/analysis/analysis.json" ] && return 0
  resume=(); [ -f "$j/checkpoint.bin" ] && resume=(--resume)
  /usr/bin/time -a -o "$j.time" -f "%e s wall %U s user" \
    "$fc" run "$1" -o "$j" --threads 1 --quiet "${resume[@]}"
  "$fc" analyze "$j" -o "$j/analysis" --no-figures -q
}
export -f one
for p in lattice gas; do
  for l in undamped arrest-1e-5 arrest-1e-4 arrest-1e-3 arrest-1e-2 arrest-1e-1; do
    printf "%s\n" "$p-$l"-mu*.toml
  done
done | xargs -P 2 -I{} bash -c 'one {}'
