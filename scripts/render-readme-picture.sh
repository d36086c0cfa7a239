#!/usr/bin/env bash
# The README's picture, docs/cumulus-day.png: the cumulus-afternoon preset at noon (sun 50°),
# golden hour (8°) and dusk (−1°), looking towards the sun, rendered by the tool and laid side by
# side with OpenImageIO's oiiotool. Usage: scripts/render-readme-picture.sh [AOAS binary]
set -euo pipefail
cd "$(dirname "$0")/.."
aoas="${1:-build/app/aoas}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for elevation in 50 8 -1; do
  python3 - "$elevation" "$work/sun$elevation.json" <<'PY'
import json, sys
style = json.load(open("styles/cumulus-afternoon.json"))
style["sun"]["elevationDeg"] = float(sys.argv[1])
style["sun"]["azimuthDeg"] = 200.0
json.dump(style, open(sys.argv[2], "w"))
PY
  "$aoas" render "$work/sun$elevation.json" -o "$work/sun$elevation.png" --size 440x260 --yaw 200 --pitch 22 --fov 75 --backend cpu >/dev/null
done
oiiotool "$work/sun50.png" "$work/sun8.png" "$work/sun-1.png" --mosaic 3x1 -o docs/cumulus-day.png
echo "wrote docs/cumulus-day.png"
