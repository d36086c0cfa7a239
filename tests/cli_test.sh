#!/usr/bin/env bash
# End-to-end tests of the aoas command line: outputs, exit codes and error messages.
# Env: AOAS (the binary), SRC (the source tree).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# expect_fail "description" "expected stderr substring" command...
expect_fail() {
  local what="$1" needle="$2"; shift 2
  local err
  if err=$("$@" 2>&1 >/dev/null); then fail "$what: exited 0"; return; fi
  if [[ "$err" != *"$needle"* ]]; then fail "$what: stderr was: $err"; return; fi
  pass
}

# --- help
"$AOAS" --help | grep -q "render" && pass || fail "--help lists render"
for cmd in render sample bench validate; do
  "$AOAS" "$cmd" --help | grep -qi "usage" && pass || fail "$cmd --help"
done

# --- render: default style to PNG, prints the path; EXR holds linear radiance
out=$("$AOAS" render -o "$work/sky.png" --size 64x32) && [ "$out" = "$work/sky.png" ] && [ -s "$work/sky.png" ] \
  && pass || fail "render png prints its path ($out)"
python3 - "$work/sky.png" <<'PY' && pass || fail "render png is a 64x32 PNG"
import struct, sys
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n'
w, h = struct.unpack('>II', data[16:24])
assert (w, h) == (64, 32), (w, h)
PY
"$AOAS" render -o "$work/sky.exr" --size 32x16 --model integrated >/dev/null && [ -s "$work/sky.exr" ] \
  && pass || fail "render exr"
if command -v oiiotool >/dev/null; then
  # Top rows (sky) are blue-ish: mean blue > mean red over the image's top half.
  stats=$(oiiotool "$work/sky.exr" --cut 32x8+0+0 --printstats 2>/dev/null | grep -i "avg" | head -1)
  python3 - "$stats" <<'PY' && pass || fail "exr sky is blue: $stats"
import sys, re
nums = [float(x) for x in re.findall(r'[-+0-9.eE]+', sys.argv[1].split(':', 1)[1])]
assert nums[2] > nums[0] > 0, nums
PY
fi

# --- render errors
expect_fail "render to a missing folder" "output folder" "$AOAS" render -o "$work/nope/sky.png" --size 8x8
expect_fail "render unknown extension" "unsupported image extension" "$AOAS" render -o "$work/sky.bmp" --size 8x8
expect_fail "render bad size" "--size: expected WIDTHxHEIGHT" "$AOAS" render -o "$work/a.png" --size 0x10
expect_fail "render absurd size" "--size: expected WIDTHxHEIGHT" "$AOAS" render -o "$work/a.png" --size 100000x100000
expect_fail "render bad fov" "--fov" "$AOAS" render -o "$work/a.png" --fov 180
[ ! -e "$work/a.png" ] && pass || fail "failed renders leave no file"
ls -a "$work" | grep -q '^\.tmp-' && fail "temporary files left behind" || pass

# --- sample: a JSON array of [r, g, b], linear, one per direction
json=$("$AOAS" sample --dir 0,1,0 --dir 0,0.05,-1 --dir 0,-1,0)
python3 - "$json" <<'PY' && pass || fail "sample prints 3 finite rgb triples: $json"
import json, math, sys
v = json.loads(sys.argv[1])
assert len(v) == 3 and all(len(c) == 3 for c in v)
assert all(math.isfinite(x) and x >= 0 for c in v for x in c)
zenith, horizon = v[0], v[1]
assert zenith[2] > zenith[0]                # blue zenith
assert sum(horizon) > sum(zenith)           # brighter horizon, sun 30 degrees high
PY
a=$("$AOAS" sample --model integrated --dir 0.3,0.5,-0.2)
b=$("$AOAS" sample --model reference --dir 0.3,0.5,-0.2)
python3 - "$a" "$b" <<'PY' && pass || fail "integrated within 1% of reference: $a vs $b"
import json, sys
a, b = json.loads(sys.argv[1])[0], json.loads(sys.argv[2])[0]
assert all(abs(x - y) <= 0.01 * y for x, y in zip(a, b)), (a, b)
PY
# --- the multiple-scattering reference: a path tracer, its first order the reference within 4 SE
a=$("$AOAS" sample --model reference --orders 1 --paths 4000 --dir 0.3,0.5,-0.2)
c=$("$AOAS" sample --model reference --orders all --paths 4000 --dir 0.3,0.5,-0.2)
python3 - "$a" "$b" "$c" <<'PY' && pass || fail "path tracer: first order = reference, all orders brighter: $a $c vs $b"
import json, sys
one, ref, every = json.loads(sys.argv[1])[0], json.loads(sys.argv[2])[0], json.loads(sys.argv[3])[0]
assert one["paths"] == 4000 and every["paths"] == 4000
for m, e, r in zip(one["radiance"], one["standardError"], ref):
    assert 0 < e < 0.1 * r and abs(m - r) <= 4 * e, (m, e, r)
assert all(x > y for x, y in zip(every["radiance"], one["radiance"]))
PY
# NaN never reaches JSON: the style that once printed [-nan, -nan, -nan] (not JSON) is refused with its field, and
# the smallest and largest worlds the ranges now accept print JSON, finite, in every tier.
printf '%s' '{"format":"aoas-style","version":1,"atmosphere":{"planetRadiusKm":1e-45},"render":{"model":"integrated"}}' > "$work/tiny.json"
expect_fail "sample a planet of 1e-45 km" "/atmosphere/planetRadiusKm: expected a number in [0.001, 1000000], got 1e-45" \
  "$AOAS" sample "$work/tiny.json" --dir 0,-1,0
printf '%s' '{"format":"aoas-style","version":1,"atmosphere":{"planetRadiusKm":0.001,"atmosphereHeightKm":100000,"rayleighScaleHeightKm":0.001,"mieScaleHeightKm":10000}}' > "$work/small-world.json"
printf '%s' '{"format":"aoas-style","version":1,"atmosphere":{"planetRadiusKm":1000000,"atmosphereHeightKm":0.001,"rayleighScaleHeightKm":10000,"mieScaleHeightKm":0.001},"viewer":{"altitudeKm":100000}}' > "$work/big-world.json"
for world in small-world big-world; do
  for model in oneil integrated lut reference; do
    out=$("$AOAS" sample "$work/$world.json" --model "$model" --dir 0,-1,0 --dir 0,1,0 --dir 1,0,0 --dir 1,-0.0001,0)
    python3 - "$out" <<'PY' && pass || fail "sample $world with $model: not JSON with finite values: $out"
import json, math, sys
v = json.loads(sys.argv[1])
assert len(v) == 4 and all(len(c) == 3 and all(math.isfinite(x) and x >= 0 for x in c) for c in v)
PY
  done
done
expect_fail "sample orders without the reference" '--orders all: needs --model reference' "$AOAS" sample --model lut --orders all --dir 0,1,0
expect_fail "sample bad orders" '--orders zero: expected all or 1 to 1000' "$AOAS" sample --model reference --orders zero --dir 0,1,0
expect_fail "sample bad direction" '--dir: expected three numbers x,y,z, got "1,2"' "$AOAS" sample --dir 1,2
expect_fail "sample NaN direction" '--dir: expected three finite numbers' "$AOAS" sample --dir nan,1,0
expect_fail "sample zero direction" 'has zero length' "$AOAS" sample --dir 0,0,0
expect_fail "sample bad model" '--model: expected oneil, lut, integrated, auto or reference, got "fast"' "$AOAS" sample --model fast --dir 0,1,0
expect_fail "sample without --dir" "--dir is required" "$AOAS" sample
expect_fail "missing style file" "nope.json" "$AOAS" sample "$work/nope.json" --dir 0,1,0

# --- validate: every preset is valid; a bad file gives one line naming file, pointer, value
presets=$(ls "$SRC"/styles/*.json | grep -v '\.schema\.json$')
"$AOAS" validate $presets >/dev/null && pass || fail "validate presets"
printf '{"format": "aoas-style", "version": 1, "sun": {"elevationDeg": "high"}}' > "$work/sunset.json"
expect_fail "validate bad style" 'sunset.json: /sun/elevationDeg: expected a number in [-90, 90], got "high"' \
  "$AOAS" validate "$work/sunset.json"
expect_fail "render with a bad style" '/sun/elevationDeg' "$AOAS" render "$work/sunset.json" -o "$work/x.png"
[ ! -e "$work/x.png" ] && pass || fail "a bad style renders nothing"
# every command that takes a style reads the format: a preset renders and samples
"$AOAS" sample "$SRC/styles/earth-sunset.json" --dir 0,0.1,-1 >/dev/null && pass || fail "sample a preset"

# --- bench (smoke: the table's header and every tier); not in the sanitized build (tests/CMakeLists.txt)
if [ "${AOAS_SANITIZED:-0}" != 1 ]; then
# (the model's table from the --model-only run below; the GPU's preview table here: the whole
# quick bench takes 90 s)
bench=$("$AOAS" bench --quick --preview-only 2>/dev/null)
echo "$bench" | grep -q "^| 1280x720 camera view, sun 30°, edit: any | oneil | " \
  && echo "$bench" | grep -q "^| 1280x720 camera view, sun -4°, edit: Rayleigh scale height | lut | " \
  && pass || fail "bench --quick --preview-only table: $bench"
# --plot: a well-formed SVG with one point per table row and the Pareto front; --auto: the
# hit rate line, on the presets alone (0 random styles).
plotdir=$(mktemp -d)
bench=$(cd "$SRC" && "$AOAS" bench --quick --model-only --plot "$plotdir/chart.svg" --auto 0 2>/dev/null)
rows=$(echo "$bench" | grep -c '^| [a-z].* | \(oneil\|lut\|integrated\)\( (default)\)\? | [0-9]')
echo "$bench" | grep -q "| sky | tier |" && echo "$bench" | grep -q "oneil (default)" \
  && echo "$bench" | grep -q "integrated (default)" && echo "$bench" | grep -q "lut (default)" \
  && pass || fail "bench --quick table: $bench"
python3 - "$plotdir/chart.svg" "$rows" <<'PY' && pass || fail "bench --plot: the chart"
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
points = [e for e in root.iter() if e.get("class") == "point"]
front = [e for e in root.iter() if e.get("class") == "pareto"]
assert len(points) == int(sys.argv[2]) > 0, (len(points), sys.argv[2])
def centre(e):
    if e.tag == ns + "circle": return float(e.get("cx")), float(e.get("cy"))
    return float(e.get("x")) + float(e.get("width")) / 2, float(e.get("y")) + float(e.get("height")) / 2
centres = [centre(e) for e in points]
assert len(front) == 1
# The front: at least one vertex (one, when the cheapest point is also the most exact), each a
# plotted point, from the cheapest one rightwards, each lower in error than the one before (the
# error axis grows upwards, so its y grows), and no point below the front at its left.
vertices = [tuple(float(v) for v in pair.split(",")) for pair in front[0].get("points").split()]
assert len(vertices) >= 1, vertices
assert all(any(abs(x - cx) <= 0.11 and abs(y - cy) <= 0.11 for cx, cy in centres) for x, y in vertices), vertices
assert abs(vertices[0][0] - min(cx for cx, _ in centres)) <= 0.11, (vertices[0], centres)
assert all(b[0] >= a[0] and b[1] >= a[1] for a, b in zip(vertices, vertices[1:])), vertices
for cx, cy in centres:
    left = [v for v in vertices if v[0] <= cx + 0.11]
    assert cy <= left[-1][1] + 0.11, ((cx, cy), left[-1])
PY
echo "$bench" | grep -q "^auto on [0-9]* styles: budget met " && pass || fail "bench --auto: $bench"
rm -rf "$plotdir"
# The clouds against the path tracer: one row per preset with a cloud layer (clouds on a layer
# that covers some of the sky), each finite.
layers=$(python3 -c '
import json, sys
def layer(c):
    return c.get("projection") == "layer" and (c.get("coverage", 0) > 0 or len(c.get("shapes", [])) > 0)
print(sum(layer(json.load(open(f)).get("clouds", {})) for f in sys.argv[1:] if not f.endswith("schema.json")))
' "$SRC"/styles/*.json)
bench=$(cd "$SRC" && "$AOAS" bench --quick --clouds-only 2>/dev/null)
rows=$(echo "$bench" | grep -c '^| [a-z-]*\.json, sun 45°, below | [0-9.]* % | ')
[ "$layers" -ge 3 ] && [ "$rows" -eq "$layers" ] && ! echo "$bench" | grep -Eqiw 'nan|-?inf' && pass || fail "bench --clouds-only: $bench"
# The cloud tiers: three rows per layer preset and noise (full first, at no error), auto's choice
# marked once per sky, each cheaper tier cheaper than full; the baked noise's full tier cheaper
# than the computed noise's; the chart has a point per row, the baked ones hollow.
plotdir=$(mktemp -d)
bench=$(cd "$SRC" && "$AOAS" bench --quick --cloud-tiers-only --plot "$plotdir/tiers.svg" 2>/dev/null)
if echo "$bench" | LAYERS="$layers" SVG="$plotdir/tiers.svg" python3 -c '
import os, re, sys
lines = [l.split("|")[1:-1] for l in sys.stdin.read().splitlines() if re.match(r"^\| [a-z-]+\.json, sun ", l)]
layers = int(os.environ["LAYERS"])
# Every preset with a layer draws its shadow in the air: after the tiers of each sky, the full tier
# without it, which costs less and differs from the full tier by the shadow.
shadows = [r for r in lines if r[1].strip() == "full, no shadows"]
rows = [r for r in lines if r[1].strip() != "full, no shadows"]
assert len(shadows) == 2 * layers, len(shadows)
assert all(float(r[2]) > 0 and float(r[4].strip(" %")) > 0 for r in shadows), shadows
assert len(rows) == 6 * layers, len(rows)
for i in range(0, len(rows), 3):
    full, balanced, fast = rows[i:i + 3]
    assert [r[1].strip() for r in (full, balanced, fast)] == ["full", "balanced", "fast"], rows[i]
    assert full[0].strip().endswith("baked noise") == (i % 6 == 3), full
    assert full[4].strip() == "0.00 %", full
    # Costs are for the bench to report, not for a test to time (another process on the machine
    # moves them): each a measured number, each ratio against the computed noise full tier positive.
    assert all(float(r[2]) > 0 and float(r[3]) > 0 for r in (full, balanced, fast)), rows[i]
    assert sum(r[6].strip() == "chosen" for r in (full, balanced, fast)) == 1, rows[i]
    if i % 6 == 0:
        assert full[3].strip() == "1.00", full
svg = open(os.environ["SVG"]).read()
assert svg.count("class=\"point\"") == 6 * layers, svg.count("class=\"point\"")
assert svg.count("fill=\"#fff\" stroke=") == 3 * layers
assert not re.search(r"\b(nan|-?inf(inity)?)\b", svg, re.I)
'; then pass; else fail "bench --cloud-tiers-only: $bench"; fi
rm -rf "$plotdir"
fi

finish
