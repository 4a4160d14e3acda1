#!/usr/bin/env bash
# Writes the seed corpus of every fuzz target into fuzz/seeds/: the report's presets as files,
# the test suite's bad inputs, and the hostile cases of issue 13. Run from the repository root
# after `cargo build --release`; the seeds are committed, so this is only needed when they change.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/rotpend
seeds=fuzz/seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{expression,scenario_file,set_override,specs}
n=0
add() { n=$((n + 1)); printf '%s' "$2" > "$seeds/$1/seed-$(printf %03d $n)"; }

for p in $(seq 1 10); do "$bin" presets --toml "$p" > "$seeds/scenario_file/preset-$(printf %02d "$p").toml"; done
for e in "pi/3" "-pi/2" "2*pi" "60 deg" "30 rpm" "(1 + 2) * 3" "1e-3" "2pi" "tau/4" "1/0" "3 furlongs" "(1" "nan" "1e400" "pi/" "" \
  "$(printf '(%.0s' {1..150})1$(printf ')%.0s' {1..150})" "$(printf -- '-%.0s' {1..200})1"; do
  add expression "$e"
done
for t in $'[model]\npole_rate = = 3\n' $'[model.link1]\nm = "heavy"\n' $'[model.link1]\nm = true\n' $'[model]\npole_rat = 1\n' \
  $'[model]\ng = nan\n' $'[initial]\ntheta2 = inf\n' $'[model.link2]\nm = -1.0\n' $'[model.link1]\nl = 0\n' $'[model.link1]\na = 1.5\n' \
  $'[model.damping]\nkind = "matrix"\nmatrix = [[1, 2], [0, 1]]\n' $'[model.damping]\nkind = "matrix"\nmatrix = [[1, 0], [0, -1]]\n' \
  $'[model.damping]\nc1 = -2\n' $'[model.damping]\nkind = "viscous"\n' $'[simulate]\nt_end = 0\n' $'[simulate]\ndt_out = 30\n' \
  $'[simulate]\nintegrator = "dop853"\ndt = 0.01\n' $'name = "../escape"\n' $'model = 3\n'; do
  add scenario_file "$t"
done
for s in $'3\nmodel.pole_rate=2*pi' $'1\nmodel.link2.m=0.5' $'3\nmodel.g=nan' $'3\nmodel.pole_rte=1' $'3\nmodel.pole_rate=2*' \
  $'4\nmodel.damping.kind=joint\nmodel.damping.c12=1' $'3\nsimulate.integrator=rk4\nsimulate.dt=-0.01' $'9\nmodel.damping.matrix=[[1, 0], [0, 1]]'; do
  add set_override "$s"
done
for s in "initial.theta1=-pi:pi:256" "model.pole_rate=0:1:3" "model.pole_rat=0:1:3" "model.pole_rate=0:1:0" \
  "model.damping.kind=0:1:3" "model.link1.m=-1:1:3" "3/16" "3/2" "0/4" "640x640" "16x4097" "35,16" "0,90" "30" "101" "-1"; do
  add specs "$s"
done
echo "seeds: $(find "$seeds" -type f | wc -l) files in $seeds"
