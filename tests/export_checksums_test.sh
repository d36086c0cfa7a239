#!/usr/bin/env bash
# Every preset (and the built-in default) exported as a small float EXR panorama on the GPU and
# on the CPU, its pixels' hash (oiiotool --hash: SHA-1 of the pixel data, not of the file, whose
# header carries the style's JSON) compared with those stored in tests/data/export-checksums.txt.
# A change to the code that is not meant to change the look must leave every line as it is; a
# change that is meant to (a model fix, a new preset) regenerates the file deliberately:
#   AOAS=build/app/aoas SRC=. bash tests/export_checksums_test.sh --update
# Env: AOAS (the binary), SRC (the source tree).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
stored="$SRC/tests/data/export-checksums.txt"
unset SOURCE_DATE_EPOCH

styles=(built-in)
for f in "$SRC"/styles/*.json; do
  name=$(basename "$f" .json)
  [ "$name" = aoas-style.schema ] || styles+=("$name")
done

: >"$work/now"
for backend in gpu cpu; do
  for name in "${styles[@]}"; do
    style=()
    [ "$name" = built-in ] || style=("$SRC/styles/$name.json")
    out="$work/$backend-$name"
    mkdir "$out"
    if ! "$AOAS" export -q "${style[@]}" --backend "$backend" --layout equirect --format exr --exr-float \
         --size 24 --name sky -o "$out" >/dev/null 2>"$work/stderr"; then
      fail "$backend $name: export failed: $(cat "$work/stderr")"
      continue
    fi
    # A GPU export that fell back to the CPU says so; its pixels would be the CPU's.
    if [ "$backend" = gpu ] && grep -q "rendering on the CPU instead" "$work/stderr"; then
      fail "$backend $name: no GPU context: $(cat "$work/stderr")"
      continue
    fi
    echo "$backend $name $(oiiotool --hash "$out/sky_equirect.exr" | awk '/SHA-1:/ {print $2}')" >>"$work/now"
  done
done

if [ "${1:-}" = --update ]; then
  {
    echo "# backend style SHA-1 of its 48x24 float EXR panorama's pixels (tests/export_checksums_test.sh --update)"
    cat "$work/now"
  } >"$stored"
  echo "wrote $stored"
  exit 0
fi

while read -r backend name sum; do
  want=$(grep -v '^#' "$stored" | awk -v b="$backend" -v n="$name" '$1 == b && $2 == n {print $3}')
  if [ -z "$want" ]; then fail "$backend $name: no stored checksum (regenerate with --update)"
  elif [ "$want" != "$sum" ]; then fail "$backend $name: pixels changed (SHA-1 $sum, stored $want)"
  else pass; fi
done <"$work/now"
stored_lines=$(grep -vc '^#' "$stored")
[ "$stored_lines" -eq "$(wc -l <"$work/now")" ] && pass || fail "the stored file lists $stored_lines exports, this run made $(wc -l <"$work/now")"
finish
