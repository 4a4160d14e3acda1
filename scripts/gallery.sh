#!/usr/bin/env bash
# Regenerates the pictures of docs/gallery.md (and the README's) into docs/images/, with the
# rotpend binary named by $ROTPEND (default: built here with `cargo build --release`).
# Needs ffmpeg for the animation's still frame. About a minute on 2 cores after the build.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ -z "${ROTPEND:-}" ]; then
  cargo build --release --quiet
  ROTPEND="$PWD/target/release/rotpend"
fi
command -v ffmpeg >/dev/null || { echo "gallery: ffmpeg is needed for the animation's frame (apt-get install ffmpeg)" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
images=docs/images
mkdir -p "$images"

# A run of the report's scenario 3: its animation (a small GIF and one still frame) and plots.
"$ROTPEND" run --preset 3 --out "$work/run" --size 360x360 --t-end 8 --quiet
cp "$work/run/animation.gif" "$images/animation.gif"
ffmpeg -loglevel error -y -i "$work/run/animation.gif" -vf "select=eq(n\,120)" -frames:v 1 "$images/hero.png"
cp "$work/run/states.png" "$images/states.png"
cp "$work/run/energy.png" "$images/energy.png"

# The analyses.
"$ROTPEND" bifurcation --preset 1 --pole-rate 0:12 --out "$work/bifurcation" --quiet
cp "$work/bifurcation/bifurcation.png" "$images/bifurcation.png"
"$ROTPEND" poincare --preset 3 --starts 8 --t-end 200 --out "$work/poincare" --quiet
cp "$work/poincare/section.png" "$images/poincare.png"
"$ROTPEND" lyapunov --preset 3 --t-end 200 --out "$work/lyapunov" --quiet
cp "$work/lyapunov/lyapunov.png" "$images/lyapunov.png"
"$ROTPEND" sweep --preset 4 --grid initial.theta1=-pi:pi:96 --grid initial.theta2=-pi:pi:96 \
  --metric final-state --set simulate.integrator=auto --out "$work/sweep" --quiet
cp "$work/sweep/heatmap.png" "$images/basins.png"

ls -l "$images"
