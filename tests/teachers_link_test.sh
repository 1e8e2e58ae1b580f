#!/bin/sh
# A program that links only metaacl_teachers must not depend on libtorch, cairo, Box2D or
# SQLite (the module graph of docs/design.md), and must run.
set -eu
program=$1
libraries=$(ldd "$program")
for heavy in torch cairo box2d sqlite; do
  if printf '%s\n' "$libraries" | grep -qi "$heavy"; then
    echo "FAIL: $program links $heavy:"; printf '%s\n' "$libraries" | grep -i "$heavy"; exit 1
  fi
done
output=$("$program" --episodes 3000)
echo "$output"
case $output in alp-gmm:*) ;; *) echo "FAIL: unexpected output"; exit 1 ;; esac
echo "ok: $(printf '%s\n' "$libraries" | wc -l) shared libraries, none of torch/cairo/box2d/sqlite"
