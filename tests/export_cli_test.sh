#!/usr/bin/env bash
# End-to-end tests of `aoas export` (files, names, the summary, every error and what it leaves
# behind), and of `aoas render` / `aoas sample` on the GPU against the CPU.
# Env: AOAS (the binary), SRC (the source tree).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# No staged or temporary file may be left in a folder, ever.
no_leftovers() {
  local dir="$1" what="$2" left
  left=$(find "$dir" -maxdepth 1 \( -name '.*.aoas-tmp-*' -o -name '.aoas-staged-*' -o -name '.tmp-*' \) 2>/dev/null)
  [ -z "$left" ] && pass || fail "$what: left behind: $left"
}

# expect_fail "description" "expected stderr substring" command...: non-zero exit, the message
# on stderr, nothing on stdout.
expect_fail() {
  local what="$1" needle="$2"; shift 2
  local out err rc
  out=$("$@" 2>"$work/stderr")
  rc=$?
  err=$(cat "$work/stderr")
  if [ "$rc" -eq 0 ]; then fail "$what: exited 0"; return; fi
  if [[ "$err" != *"$needle"* ]]; then fail "$what: stderr was: $err"; return; fi
  if [ -n "$out" ]; then fail "$what: printed to stdout: $out"; return; fi
  pass
}

# expect_empty "description" dir: the folder holds no file at all.
expect_empty() {
  local left
  left=$(ls -A "$2")
  [ -z "$left" ] && pass || fail "$1: files left: $left"
}

exp() { "$AOAS" export -q --backend cpu "$@"; }

# --- a plain export: six faces px nx py ny pz nz + the sidecar, and a summary listing them
mkdir "$work/out"
summary=$(exp -o "$work/out" --size 8) && pass || fail "export to an empty folder"
for id in px nx py ny pz nz; do
  [ -s "$work/out/AOAS-default_$id.exr" ] && pass || fail "face $id written"
  [[ "$summary" == *"$work/out/AOAS-default_$id.exr"* ]] && pass || fail "summary lists face $id: $summary"
done
[ -s "$work/out/AOAS-default.aoas.json" ] && pass || fail "sidecar written"
[[ "$summary" == "exported 7 files in "*"CPU evaluator"* ]] && pass || fail "summary header: $summary"
[ "$(ls -A "$work/out" | wc -l)" -eq 7 ] && pass || fail "exactly 7 files: $(ls -A "$work/out")"
no_leftovers "$work/out" "a plain export"
python3 - "$work/out/AOAS-default.aoas.json" <<'PY' && pass || fail "sidecar lists the faces in order"
import json, sys
side = json.load(open(sys.argv[1]))
names = [f["file"] for f in side["files"]]
assert names == ["AOAS-default_%s.exr" % i for i in ("px", "nx", "py", "ny", "pz", "nz")], names
assert [f["face"] for f in side["files"]] == ["+X", "-X", "+Y", "-Y", "+Z", "-Z"]
assert side["target"] == "opengl" and side["layout"] == "faces" and side["faceSize"] == 8
PY

# --- the GPU is the default backend and is used here (headless EGL): no fallback warning
mkdir "$work/gpu"
summary=$("$AOAS" export -q -o "$work/gpu" --size 8 2>"$work/stderr") && pass || fail "export on the GPU"
[[ "$summary" == *"(GPU ("* ]] && pass || fail "the default backend is the GPU: $summary"
[ ! -s "$work/stderr" ] && pass || fail "GPU export warned: $(cat "$work/stderr")"

# --- every target's default layout and format, and its names
declare -A want=(
  [opengl]="AOAS-default_px.exr AOAS-default_nz.exr"
  [unity]="AOAS-default_equirect.exr"
  [unreal]="AOAS-default_equirect.hdr"
  [godot]="AOAS-default_equirect.exr"
  [threejs]="AOAS-default_px.hdr AOAS-default_nz.hdr"
  [babylon]="AOAS-default_px.png AOAS-default_nz.png"
  [blender]="AOAS-default_equirect.exr"
)
for target in "${!want[@]}"; do
  mkdir "$work/t-$target"
  exp -o "$work/t-$target" --size 4 --target "$target" >/dev/null || fail "export --target $target"
  for f in ${want[$target]} AOAS-default.aoas.json; do
    [ -s "$work/t-$target/$f" ] && pass || fail "--target $target writes $f: $(ls "$work/t-$target")"
  done
done
mkdir "$work/unity-faces"
exp -o "$work/unity-faces" --size 4 --target unity --layout faces >/dev/null
for f in px_left nx_right py_up ny_down pz_front nz_back; do
  [ -s "$work/unity-faces/AOAS-default_$f.exr" ] && pass || fail "unity faces carry the skybox slot: $f"
done
mkdir "$work/strip" "$work/cross"
exp -o "$work/strip" --size 4 --layout strip --format png >/dev/null && [ -s "$work/strip/AOAS-default_strip.png" ] \
  && pass || fail "strip png"
exp -o "$work/cross" --size 4 --layout cross --format hdr --png16 >/dev/null && [ -s "$work/cross/AOAS-default_cross.hdr" ] \
  && pass || fail "cross hdr"

# --- errors: the documented message, a non-zero exit, no files
mkdir "$work/err"
# A missing output folder is made, as mkdir -p does; what cannot be made is refused, nothing left.
exp -o "$work/made/a/b" --size 4 >/dev/null && [ -s "$work/made/a/b/AOAS-default_px.exr" ] && pass \
  || fail "a missing output folder is made"
touch "$work/regular-file"
expect_fail "output folder under a regular file" "$work/regular-file/sub: cannot create the output folder: Not a directory" \
  exp -o "$work/regular-file/sub" --size 4
expect_fail "a refused export into a missing folder" "--layout faces: Unreal Engine loads equirect" \
  exp -o "$work/never/made" --size 4 --target unreal --layout faces
[ ! -e "$work/never" ] && pass || fail "a refused export left the folder it would have made"
# Root may write anywhere a mode allows; /proc takes no new files even from root.
expect_fail "unwritable output folder (/proc)" "/proc/AOAS-default_px.exr: cannot write" exp -o /proc --size 4
no_leftovers /proc "an export into /proc"
if [ "$(id -u)" != 0 ]; then
  mkdir "$work/readonly" && chmod 555 "$work/readonly"
  expect_fail "read-only output folder" "output folder is not writable" exp -o "$work/readonly" --size 4
  expect_empty "read-only output folder" "$work/readonly"
fi
for size in 0 -5 16385 100000; do
  expect_fail "--size $size" "--size: expected a face size in [1, 16384], got $size" exp -o "$work/err" --size="$size"
done
expect_fail "--size -5 (separate argument)" "got -5" exp -o "$work/err" --size -5
expect_fail "--size abc" "--size" exp -o "$work/err" --size abc
expect_fail "--size 99999999999" "--size" exp -o "$work/err" --size 99999999999
expect_fail "a cross too big for memory" "--size 8000: a cross image would need 8789 MiB (at most 6144 MiB)" \
  exp -o "$work/err" --size 8000 --layout cross
expect_fail "bad --target" '--target: expected opengl, unity, unreal, godot, threejs, babylon or blender, got "maya"' \
  exp -o "$work/err" --size 4 --target maya
expect_fail "bad --layout" '--layout: expected faces, strip, cross or equirect, got "sphere"' \
  exp -o "$work/err" --size 4 --layout sphere
expect_fail "bad --format" '--format: expected exr, hdr or png, got "jpg"' exp -o "$work/err" --size 4 --format jpg
expect_fail "bad --backend" '--backend: expected gpu or cpu, got "tpu"' "$AOAS" export -q -o "$work/err" --size 4 --backend tpu
expect_fail "--model reference" "--model: export renders oneil, lut, integrated or auto" exp -o "$work/err" --size 4 --model reference
expect_fail "unreal faces" "--layout faces: Unreal Engine loads equirect" exp -o "$work/err" --size 4 --target unreal --layout faces
expect_fail "blender strip" "--layout strip: Blender loads equirect" exp -o "$work/err" --size 4 --target blender --layout strip
expect_fail "godot faces" "--layout faces: Godot 4 loads equirect, strip (Godot imports a cubemap only from one image laid out 6x1, 1x6, 2x3 or 3x2: use --layout strip" exp -o "$work/err" --size 4 --target godot --layout faces
expect_fail "godot cross" "--layout cross: Godot 4 loads equirect, strip (" exp -o "$work/err" --size 4 --target godot --layout cross
expect_fail "threejs cross" "--layout cross: three.js loads faces, equirect" exp -o "$work/err" --size 4 --target threejs --layout cross
expect_fail "missing style file" "nope.json" exp "$work/nope.json" -o "$work/err" --size 4
expect_empty "failed exports" "$work/err"

# --- a full disk: every file goes through one staged write that checks each write,
# the flush and the close; on failure nothing is left and the message names the file asked for
# and the system's reason. By fault injection (AOAS_FAULT_WRITE_AFTER=N: the write carrying the
# process's byte N+1 fails with ENOSPC) at the first byte, inside an image, and in the last file
# of an export (its sidecar); then on a real 1 MiB tmpfs where this machine can mount one.
mkdir "$work/full"
for ext in png exr hdr; do
  for n in 0 1000; do
    AOAS_FAULT_WRITE_AFTER=$n expect_fail "render .$ext on a disk full after $n bytes" \
      "$work/full/sky.$ext: cannot write: No space left on device" \
      "$AOAS" render -o "$work/full/sky.$ext" --size 96x54 --model oneil --backend cpu
  done
done
expect_empty "render on a full disk" "$work/full"
mkdir "$work/fullexp"
exp -o "$work/fullexp" --size 8 --name sky >/dev/null && pass || fail "export for the full-disk sizes"
total=$(cat "$work/fullexp"/* | wc -c)
sidecar_bytes=$(wc -c < "$work/fullexp/sky.aoas.json")
rm -f "$work/fullexp"/*
AOAS_FAULT_WRITE_AFTER=$((total - sidecar_bytes / 2)) expect_fail "export with the disk full in the sidecar" \
  "$work/fullexp/sky.aoas.json: cannot write: No space left on device" exp -o "$work/fullexp" --size 8 --name sky
expect_empty "export with the disk full in the sidecar" "$work/fullexp"
AOAS_FAULT_WRITE_AFTER=10 expect_fail "export with the disk full in the first face" \
  "$work/fullexp/sky_px.exr: cannot write: No space left on device" exp -o "$work/fullexp" --size 8 --name sky
expect_empty "export with the disk full in the first face" "$work/fullexp"
if unshare -m true 2>/dev/null; then
  # A private mount namespace: the tmpfs is gone when the shell is.
  out=$(unshare -m bash -c '
    set -u
    d="$1"; aoas="$2"
    mkdir -p "$d" && mount -t tmpfs -o size=1m tmpfs "$d" || { echo "cannot mount"; exit 3; }
    "$aoas" render -o "$d/sky.png" --size 2400x1200 --model oneil --backend cpu 2>&1; echo "render rc=$?"
    "$aoas" export -q --backend cpu -o "$d/exp" --size 1024 --format hdr --name sky 2>&1; echo "export rc=$?"
    echo "left: [$(ls -A "$d" | tr "\n" " ")]"
  ' bash "$work/tmpfs" "$AOAS")
  [[ "$out" == *"$work/tmpfs/sky.png: cannot write: No space left on device"*"render rc=1"* ]] && pass \
    || fail "render on a 1 MiB tmpfs: $out"
  [[ "$out" == *"$work/tmpfs/exp/sky_"*": cannot write: No space left on device"*"export rc=1"* ]] && pass \
    || fail "export on a 1 MiB tmpfs: $out"
  [[ "$out" == *"left: []"* ]] && pass || fail "a 1 MiB tmpfs kept files after the failed writes: $out"
else
  echo "note: no mount namespace here (unshare -m): the real-tmpfs check is left to fault injection"
fi

# --- existing files: refused without --force (untouched), replaced with it
sum_before=$(cat "$work/out"/* | md5sum)
expect_fail "existing files without --force" "$work/out/AOAS-default_px.exr: exists (use --force to overwrite)" \
  exp -o "$work/out" --size 8
[ "$(cat "$work/out"/* | md5sum)" = "$sum_before" ] && pass || fail "a refused export changed the files"
mkdir "$work/partial" && touch "$work/partial/AOAS-default.aoas.json"
expect_fail "an existing sidecar alone without --force" "AOAS-default.aoas.json: exists" exp -o "$work/partial" --size 4
[ "$(ls -A "$work/partial")" = "AOAS-default.aoas.json" ] && [ ! -s "$work/partial/AOAS-default.aoas.json" ] \
  && pass || fail "a refused export wrote beside an existing sidecar: $(ls -A "$work/partial")"
exp -o "$work/out" --size 6 --force >/dev/null && pass || fail "--force replaces"
[ "$(cat "$work/out"/* | md5sum)" != "$sum_before" ] && pass || fail "--force did not replace the files"
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["faceSize"] == 6' "$work/out/AOAS-default.aoas.json" \
  && pass || fail "--force replaced the sidecar"
[ "$(ls -A "$work/out" | wc -l)" -eq 7 ] && pass || fail "--force: still 7 files"
no_leftovers "$work/out" "--force"

# --- a folder where a file must go: refused before anything is written, even with --force
mkdir -p "$work/blocked/AOAS-default_ny.exr"
expect_fail "a folder in the way" "AOAS-default_ny.exr: is a folder" exp -o "$work/blocked" --size 4 --force
[ "$(ls -A "$work/blocked")" = "AOAS-default_ny.exr" ] && pass || fail "a blocked export left files: $(ls -A "$work/blocked")"
no_leftovers "$work/blocked" "a blocked export"

# --- a style (or --name) that tries to leave the output folder writes only inside it
mkdir -p "$work/jail/a/b/out"
python3 - "$SRC/styles/default.json" "$work/jail/evil.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["name"] = "../../x"
json.dump(s, open(sys.argv[2], "w"))
PY
summary=$(exp "$work/jail/evil.json" -o "$work/jail/a/b/out" --size 4) && pass || fail "export of a style named ../../x"
outside=$(find "$work/jail" -type f ! -path "$work/jail/a/b/out/*" ! -name evil.json)
[ -z "$outside" ] && pass || fail "files outside the output folder: $outside"
[ "$(ls "$work/jail/a/b/out" | wc -l)" -eq 7 ] && [ -z "$(ls "$work/jail/a/b/out" | grep -v '^x[_.]')" ] \
  && pass || fail "files named from the style: $(ls "$work/jail/a/b/out")"
exp -o "$work/jail/a/b/out" --size 4 --name "../../../y" >/dev/null && pass || fail "--name ../../../y"
outside=$(find "$work/jail" -type f ! -path "$work/jail/a/b/out/*" ! -name evil.json)
[ -z "$outside" ] && pass || fail "--name wrote outside the output folder: $outside"
[ -s "$work/jail/a/b/out/y.aoas.json" ] && pass || fail "--name ../../../y is named y: $(ls "$work/jail/a/b/out")"

# --- render and sample: the GPU agrees with the CPU (within 1e-4 relative; measured ~1e-6; the
# default style is auto -> lut, a clear sky read from its view table through a log and an exp,
# where the GPU's differ from libm's by up to 6e-4: 1e-3 there)
"$AOAS" render --backend gpu -o "$work/gpu.exr" --size 40x24 --yaw 30 --pitch 5 >/dev/null 2>"$work/stderr" \
  && pass || fail "render --backend gpu"
[ ! -s "$work/stderr" ] && pass || fail "render --backend gpu fell back: $(cat "$work/stderr")"
"$AOAS" render --backend cpu -o "$work/cpu.exr" --size 40x24 --yaw 30 --pitch 5 >/dev/null && pass || fail "render --backend cpu"
if ! command -v oiiotool >/dev/null; then
  fail "oiiotool is missing (Debian: openimageio-tools, in scripts/install-deps.sh): cannot compare the renders"
else
  # EXR half on both: the same half rounding unless GPU and CPU straddle a rounding boundary
  # (one half ulp, 2^-11); the comparison allows that and 1e-4 on top, for 99.5% of values.
  oiiotool --dumpdata "$work/gpu.exr" >"$work/gpu.txt" 2>/dev/null
  oiiotool --dumpdata "$work/cpu.exr" >"$work/cpu.txt" 2>/dev/null
  python3 - "$work/gpu.txt" "$work/cpu.txt" <<'PY' && pass || fail "render: GPU and CPU images agree"
import re, sys
def values(path):
    out = []
    for line in open(path):
        if ":" in line and line.lstrip().startswith("Pixel"):
            out += [float(x) for x in re.findall(r"[-+0-9.eE]+", line.split(":", 1)[1])]
    return out
g, c = values(sys.argv[1]), values(sys.argv[2])
assert len(g) == len(c) == 40 * 24 * 3, (len(g), len(c))
ok = sum(abs(a - b) <= (2 ** -11 + 1e-3) * abs(b) + 1e-7 for a, b in zip(g, c))
assert ok >= 0.995 * len(c), (ok, len(c))
PY
fi
dirs=(--dir 0,1,0 --dir 0,0.05,-1 --dir 0.7,0.2,0.3 --dir -0.4,0.6,0.5 --dir 0,-1,0 --dir 0.3,-0.2,-1)
# (Each aoas process takes ~0.4 s to start: a few pairs, not every preset; test_export.cpp
# compares the backends on every preset.)
for pair in ":oneil" ":integrated" "$SRC/styles/earth-sunset.json:integrated" "$SRC/styles/mars-sunset.json:oneil"; do
  style=${pair%:*} model=${pair##*:}
  {
    g=$("$AOAS" sample $style --model $model --backend gpu "${dirs[@]}" 2>"$work/stderr") || fail "sample --backend gpu"
    [ ! -s "$work/stderr" ] || fail "sample --backend gpu fell back: $(cat "$work/stderr")"
    c=$("$AOAS" sample $style --model $model --backend cpu "${dirs[@]}")
    python3 - "$g" "$c" <<'PY' && pass || fail "sample ${style:-default} $model: GPU $g vs CPU $c"
import json, sys
g, c = json.loads(sys.argv[1]), json.loads(sys.argv[2])
assert len(g) == len(c) == 6
for a, b in zip(g, c):
    for x, y in zip(a, b):
        assert abs(x - y) <= 1e-4 * abs(y) + 1e-12, (x, y)
PY
  }
done

finish
