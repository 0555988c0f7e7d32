#!/usr/bin/env bash
# Runs and analyses every configuration of DIR not yet done, two at a time with one thread
# each (the lattice piles first), recording wall and CPU seconds in NAME.time; an
# interrupted pile resumes from its checkpoint. Usage: bash run.sh DIR [FORCECHAIN]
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
printf "%s\n" lattice-*.toml gas-*.toml | xargs -P 2 -I{} bash -c 'one {}'
