#!/bin/sh
# Study d of docs/contact-models.md: cohesive piles (DMT) at Bond numbers Bo = F_c/(m g) of
# 0, 1, 10 and 100 for the paper's grains (d = 2.5 mm, ρ = 2650 kg/m³: m g = 2.125e-4 N,
# R* = d/4, so w = Bo · m g / (2π R*) = Bo · 0.0541 J/m²), μ = 0.5, 3 seeds, 3000 grains,
# the default configuration otherwise. Finished piles are reused.
# Usage: sh run.sh DIR [FORCECHAIN] [GRAINS]
set -e
dir=$1; fc=${2:-forcechain}; grains=${3:-3000}
mkdir -p "$dir"
for bo in 0 1 10 100; do
  if [ "$bo" = 0 ]; then set --; else
    w=$(python3 -c "import math; r=1.25e-3; m=2650*4/3*math.pi*r**3; print(repr($bo*m*9.8/(2*math.pi*r/2)))")
    set -- --set 'contact.cohesion="dmt"' --set "material.surface_energy=$w"
  fi
  "$fc" paper --grains "$grains" --friction 0.5 --seeds "${SEEDS:-3}" -o "$dir/bo$bo" --quiet "$@"
done
