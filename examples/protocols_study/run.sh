#!/bin/sh
# Runs and analyses every configuration of DIR not yet run (one thread each, one at a time),
# recording wall and CPU seconds in LABEL.time. Usage: sh run.sh DIR [FORCECHAIN]
set -e
dir=$1; fc=${2:-forcechain}
cd "$dir"
for cfg in *.toml; do
  j=${cfg%.toml}
  [ -f "$j/analysis/analysis.json" ] && continue
  /usr/bin/time -f "%e s wall %U s user" "$fc" run "$cfg" -o "$j" --threads 1 --quiet 2> "$j.time"
  "$fc" analyze "$j" -o "$j/analysis" --no-figures -q
done
