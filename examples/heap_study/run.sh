#!/bin/sh
# Studies b and c of docs/contact-models.md: heaps from a point source (a rain through a
# source 2 d wide at the middle of a flat floor 80 d wide, x not periodic, 400 grains of
# the paper's sand, the default settling and stop rule). Without rolling resistance the
# grains roll off a flat floor, so every heap has μ_r > 0 (grains and floor alike).
#   b: μ = 0.5 with μ_r = 0.05, 0.1, 0.2, and μ = 0.3, 0.75 with μ_r = 0.1, 3 seeds each;
#   c: μ = 0.5, μ_r = 0.1, seeds 4 to 12 (with b's 3: 12 heaps).
# Runs and analyses every heap not yet done, two at a time, one thread each.
# Usage: sh run.sh DIR [FORCECHAIN] [GRAINS]
set -e
dir=$1; fc=${2:-forcechain}; grains=${3:-400}
mkdir -p "$dir"
jobs=""
add() { jobs="$jobs mu$1-mur$2-s$3"; }
for s in 1 2 3; do
  for mur in 0.05 0.1 0.2; do add 0.5 $mur $s; done
  add 0.3 0.1 $s; add 0.75 0.1 $s
done
for s in 4 5 6 7 8 9 10 11 12; do add 0.5 0.1 $s; done
for j in $jobs; do
  mu=${j#mu}; mu=${mu%%-*}; mur=${j#*-mur}; mur=${mur%%-*}; s=${j##*-s}
  cat > "$dir/$j.toml" <<TOML
[grains]
count = $grains
seed = $s
[material]
friction = $mu
rolling_friction = $mur
[contact]
rolling = "epsd"
[domain]
width = 0.2
periodic = false
[deposit]
protocol = "rain"
source_x = 0.1
source_width = 0.005
rate = 60000.0
[time]
max_time = 20.0
TOML
done
cd "$dir"
printf '%s\n' $jobs | xargs -P 2 -I J sh -c \
  '[ -f J/analysis/analysis.json ] || { "'"$fc"'" run J.toml -o J --threads 1 --quiet && "'"$fc"'" analyze J -o J/analysis --no-figures --quiet; }'
