#!/usr/bin/env bash
# `aoas edit` end to end: a scripted session under a virtual X display (screenshots, an
# edit, undo, redo, save, a clean quit), quick key taps, two editors at once and the recovery
# of crashed ones, a failing script, and the no-display fallback export.
# Env: AOAS (the binary), SRC (the source tree).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

if ! command -v xvfb-run >/dev/null; then
  echo "SKIP: xvfb-run is not installed (Debian: xvfb)"
  exit 77
fi

# Settings, layout and the recovery files go to a folder of this test's own.
export XDG_CONFIG_HOME="$work/config"
cfg="$XDG_CONFIG_HOME/aoas"
xvfb() { timeout 120 xvfb-run -a -s "-screen 0 1280x800x24" "$@"; }

# A PNG's size and how varied its pixels are (8-bit RGB or RGBA, no external modules).
png_stats() {
  python3 - "$1" "${2:-0}" "${3:-0}" "${4:-0}" "${5:-0}" <<'PY'
import struct, sys, zlib
path, x0, y0, x1, y1 = sys.argv[1], *map(int, sys.argv[2:])
data = open(path, 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
pos, idat, width = 8, b'', 0
while pos < len(data):
    length, kind = struct.unpack('>I4s', data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + length]
    if kind == b'IHDR':
        width, height, depth, colour = struct.unpack('>IIBB', body[:10])
        assert depth == 8 and colour in (2, 6), (depth, colour)
        channels = 3 if colour == 2 else 4
    elif kind == b'IDAT':
        idat += body
    pos += 12 + length
raw, stride, rows, prev = zlib.decompress(idat), width * channels, [], bytearray(width * channels)
for y in range(height):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - channels] if i >= channels else 0
        b, c = prev[i], prev[i - channels] if i >= channels else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + b) & 255
        elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(line); prev = line
x1, y1 = (x1 or width), (y1 or height)
pixels = [tuple(rows[y][x * channels:x * channels + 3]) for y in range(y0, y1, 4) for x in range(x0, x1, 4)]
mean = [sum(p[k] for p in pixels) / len(pixels) for k in range(3)]
print(width, height, len(set(pixels)), *(round(m) for m in mean))
PY
}

pooh="$SRC/styles/winnie-the-pooh.json"

# --- a scripted session: screenshot, edit, undo, redo, save, dome view, clean quit
cat > "$work/session.txt" <<EOS
# let the window map and the preview refine
frames 6
screenshot $work/camera.png
set /sun/elevationDeg 12
frames 2
undo
redo
save $work/saved.json
view dome
frames 4
screenshot $work/dome.png
quit
EOS
start=$(date +%s)
xvfb "$AOAS" edit "$pooh" --script "$work/session.txt" >"$work/session.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] && pass || fail "scripted session exited $rc: $(cat "$work/session.log")"
echo "scripted session: $(($(date +%s) - start)) s"

for shot in camera dome; do
  if [ -s "$work/$shot.png" ] && stats=$(png_stats "$work/$shot.png"); then
    read -r w h colours r g b <<<"$stats"
    # A whole editor window, and far more than a flat fill: panels, text and a sky gradient.
    [ "$w" -ge 640 ] && [ "$h" -ge 400 ] && [ "$colours" -gt 200 ] && pass \
      || fail "$shot.png looks empty: ${w}x${h}, $colours colours, mean ($r, $g, $b)"
  else
    fail "$shot.png was not written"
  fi
done
# The preview (right of the style panel) shows a lit sky, not the dark window background.
if [ -s "$work/camera.png" ]; then
  read -r _ _ colours r g b <<<"$(png_stats "$work/camera.png" 600 120 1200 400)"
  [ "$((r + g + b))" -gt 150 ] && [ "$colours" -gt 50 ] && pass \
    || fail "the camera preview is dark or flat: $colours colours, mean ($r, $g, $b)"
fi

python3 - "$work/saved.json" <<'PY' && pass || fail "saved file holds the redone sun elevation"
import json, sys
style = json.load(open(sys.argv[1]))
assert style["sun"]["elevationDeg"] == 12, style["sun"]
assert style["name"] == "Winnie-the-Pooh", style["name"]
PY
recovery_files() { ls "$cfg" | grep '^recovery' | tr '\n' ' '; }
[ -z "$(recovery_files)" ] && pass || fail "a clean quit leaves no recovery or lock file: $(recovery_files)"
grep -q "saved.json" "$cfg/editor-settings.json" 2>/dev/null && pass || fail "the saved file is in the recent files"
[ -s "$cfg/imgui.ini" ] && pass || fail "the ImGui layout is remembered"

# A style file's sun elevation, as %g prints it (12, not 12.0).
elevation() { python3 -c 'import json, sys; print("%g" % json.load(open(sys.argv[1]))["sun"]["elevationDeg"])' "$1"; }

# --- quick taps: Ctrl+Z twice and Ctrl+S, each pressed and let go before the next frame (through
# the window's key callback, as X delivers them), undo twice and save
cp "$pooh" "$work/keys.json"
cat > "$work/keys.txt" <<EOS
frames 3
set /sun/elevationDeg 12
set /sun/elevationDeg 14
set /sun/elevationDeg 16
key ctrl+z ctrl+z
key ctrl+s
frames 2
quit
EOS
if xvfb "$AOAS" edit "$work/keys.json" --script "$work/keys.txt" >"$work/keys.log" 2>&1; then
  [ "$(elevation "$work/keys.json")" = "12" ] && pass \
    || fail "two quick Ctrl+Z and a Ctrl+S leave the sun at 12 in keys.json, not $(elevation "$work/keys.json")"
else
  fail "the key-tap session failed: $(cat "$work/keys.log")"
fi

# --- two editors at once: each keeps its own recovery file, and neither offers, overwrites or
# removes the other's
cat > "$work/crashing.txt" <<EOS
set /sun/elevationDeg 11
frames 100000
EOS
xvfb "$AOAS" edit --script "$work/crashing.txt" >"$work/crashing.log" 2>&1 &
crashing_job=$!
# Its file, recovery-<pid>.json, is written with the first unsaved change.
for _ in $(seq 1 300); do ls "$cfg" | grep -q '^recovery-[0-9]*\.json$' && break; sleep 0.2; done
crashing_file=$(ls "$cfg" | grep '^recovery-[0-9]*\.json$' | head -1)
crashing_pid=${crashing_file#recovery-}
crashing_pid=${crashing_pid%.json}
if [ -n "$crashing_file" ]; then
  pass
  cat > "$work/second.txt" <<EOS
set /sun/elevationDeg 22
frames 10
save $work/second.json
# The running editor's file is not offered here: this command fails, and the script with it.
recovery discard
EOS
  xvfb "$AOAS" edit --script "$work/second.txt" >"$work/second.log" 2>&1
  grep -q "second.txt:5: recovery: no recovery file is offered" "$work/second.log" && pass \
    || fail "a second editor does not offer a running editor's recovery file: $(cat "$work/second.log")"
  python3 - "$cfg/$crashing_file" <<'PY' && pass || fail "the second editor left the first's recovery file as it was"
import json, sys
assert json.load(open(sys.argv[1]))["style"]["sun"]["elevationDeg"] == 11
PY
  [ "$(recovery_files)" = "$crashing_file ${crashing_file%.json}.lock " ] && pass \
    || fail "the second editor's clean quit removed its own files only: $(recovery_files)"

  # A crash: nothing removes the file, and the lock goes with the process.
  kill -9 "$crashing_pid"
  wait "$crashing_job" 2>/dev/null
  # A recovery.json from an earlier version (one file for every editor), older than the crash.
  python3 - "$cfg/$crashing_file" "$cfg/recovery.json" <<'PY'
import json, os, sys, time
recovery = json.load(open(sys.argv[1]))
recovery["style"]["sun"]["elevationDeg"] = 33
json.dump(recovery, open(sys.argv[2], "w"))
os.utime(sys.argv[2], (time.time() - 3600, time.time() - 3600))
PY
  # Both are offered, one after the other, the newest first.
  cat > "$work/recover.txt" <<EOS
recovery recover
save $work/recovered-1.json
recovery recover
save $work/recovered-2.json
quit
EOS
  if xvfb "$AOAS" edit --script "$work/recover.txt" >"$work/recover.log" 2>&1; then
    [ "$(elevation "$work/recovered-1.json")" = "11" ] && [ "$(elevation "$work/recovered-2.json")" = "33" ] \
      && pass || fail "the crashed editor's changes (11) and then the legacy file's (33) are recovered"
    [ -z "$(recovery_files)" ] && pass || fail "recovered files and their locks are removed: $(recovery_files)"
  else
    fail "recovering after a crash failed: $(cat "$work/recover.log")"
  fi
else
  fail "the first editor wrote no recovery-<pid>.json: $(ls "$cfg") $(cat "$work/crashing.log")"  # its timeout ends it
fi

# --- a script that fails stops the editor with its line and the loader's message
printf 'frames 1\nset /sun/elevationDeg 120\nquit\n' >"$work/bad.txt"
if xvfb "$AOAS" edit --script "$work/bad.txt" >"$work/bad.log" 2>&1; then
  fail "a failing script exits 0"
else
  grep -q "bad.txt:2: .*/sun/elevationDeg: expected a number in \[-90, 90\], got 120" "$work/bad.log" && pass \
    || fail "a failing script names its line and the error: $(cat "$work/bad.log")"
fi

# --- no display: a headless export of the style, saying so
mkdir -p "$work/headless"
start=$(date +%s)
if env -u DISPLAY "$AOAS" edit "$pooh" --output "$work/headless" >"$work/headless.log" 2>&1; then
  grep -q "no display" "$work/headless.log" && pass || fail "the fallback says why: $(cat "$work/headless.log")"
  [ "$(ls "$work/headless" | wc -l)" -ge 2 ] && ls "$work/headless" | grep -q "aoas.json" && pass \
    || fail "the fallback wrote images and a sidecar: $(ls "$work/headless")"
else
  fail "the no-display fallback failed: $(cat "$work/headless.log")"
fi
echo "fallback export: $(($(date +%s) - start)) s"

finish
