#!/bin/sh
# Study a of docs/contact-models.md: the paper's pile with rolling resistance. One
# `forcechain paper` sweep per μ_r (`epsd`, ρ, E, ν, e, the protocol and the stop rule the
# default configuration's), at μ = 0.5 and 0.75, 3 seeds, 3000 grains; μ_r = 0 is the plain
# pile (no rolling law). Finished piles are reused. Usage: sh run.sh DIR [FORCECHAIN] [GRAINS]
set -e
dir=$1; fc=${2:-forcechain}; grains=${3:-3000}
mkdir -p "$dir"
for mur in 0 0.02 0.05 0.1; do
  if [ "$mur" = 0 ]; then set --; else
    set -- --set 'contact.rolling="epsd"' --set "material.rolling_friction=$mur"
  fi
  "$fc" paper --grains "$grains" --friction 0.5,0.75 --seeds "${SEEDS:-3}" -o "$dir/mur$mur" --quiet "$@"
done
