#!/usr/bin/env bash
# Regenerates the pictures of docs/gallery.md (and the README's) into docs/images/, with the
# rotpend binary named by $ROTPEND (default: built here with `cargo build --release`).
# Needs ffmpeg for the animation's still frame (and ImageMagick, if installed, to shrink the
# pictures). About a minute on 2 cores after the build.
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

# A picture at half its size (or $3) with at most 96 colours, to keep the repository small:
# ImageMagick where it is installed, ffmpeg otherwise (full colour).
shrink() {
  if [ -x /usr/bin/convert ]; then
    /usr/bin/convert "$1" -resize "${3:-50%}" -colors 96 "$2"
  else
    local pct=${3:-50%}
    ffmpeg -loglevel error -y -i "$1" -vf "scale=iw*${pct%\%}/100:-1" "$2"
  fi
}

# A run of the report's scenario 3: its animation (a small GIF and one still frame) and plots.
"$ROTPEND" run --preset 3 --out "$work/run" --size 320x320 --t-end 6 --quiet
cp "$work/run/animation.gif" "$images/animation.gif"
"$ROTPEND" run --preset 3 --out "$work/hero" --size 480x480 --t-end 2.5 --quiet
ffmpeg -loglevel error -y -i "$work/hero/animation.gif" -vf "select=eq(n\,72)" -frames:v 1 "$work/hero.png"
shrink "$work/hero.png" "$images/hero.png" 100%
shrink "$work/run/states.png" "$images/states.png"
shrink "$work/run/energy.png" "$images/energy.png"

# The analyses.
"$ROTPEND" bifurcation --preset 1 --pole-rate 0:12 --out "$work/bifurcation" --quiet
shrink "$work/bifurcation/bifurcation.png" "$images/bifurcation.png"
"$ROTPEND" poincare --preset 3 --starts 8 --t-end 200 --out "$work/poincare" --quiet
shrink "$work/poincare/section.png" "$images/poincare.png"
"$ROTPEND" lyapunov --preset 3 --t-end 200 --out "$work/lyapunov" --quiet
shrink "$work/lyapunov/lyapunov.png" "$images/lyapunov.png"
"$ROTPEND" sweep --preset 4 --grid initial.theta1=-pi:pi:96 --grid initial.theta2=-pi:pi:96 \
  --metric final-state --set simulate.integrator=auto --out "$work/sweep" --quiet
shrink "$work/sweep/heatmap.png" "$images/basins.png"

ls -l "$images"
