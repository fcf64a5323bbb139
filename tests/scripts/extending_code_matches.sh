#!/usr/bin/env bash
# docs/extending.md shows the complete code of the example project so that a reader needs neither
# examples/ nor the headers open; examples/ is the built and tested version of that code (CI builds it
# against the installed package, tools/check-example.sh). This check keeps the two the same: every
# block introduced by a line `<!-- file: PATH -->` must equal PATH byte for byte, and every source
# file of examples/ must be shown.
# Usage: extending_code_matches.sh SOURCE_DIR
set -euo pipefail
cd "${1:?usage: $0 SOURCE_DIR}"
doc=docs/extending.md
work=$(mktemp -d "${TMPDIR:-/tmp}/extending-code.XXXXXX")
trap 'rm -rf "$work"' EXIT

# Split the blocks out: after a marker line, the next fenced block is the file's text.
awk -v dir="$work" '
  /^<!-- file: .* -->$/ { path = $3; pending = 1; next }
  pending && /^```/ { inside = 1; pending = 0; out = dir "/" NR ".block"; print path > (dir "/" NR ".path"); next }
  inside && /^```$/ { inside = 0; close(out); next }
  inside { print > out }
' "$doc"

status=0
shown=()
for p in "$work"/*.path; do
  [[ -e "$p" ]] || break
  path=$(cat "$p")
  block=${p%.path}.block
  shown+=("$path")
  if [[ ! -f "$path" ]]; then
    echo "$doc: shows $path, which does not exist"
    status=1
  elif ! diff -u "$path" "$block" > "$work/diff"; then
    echo "$doc: its copy of $path differs from the file (- file, + doc):"
    cat "$work/diff"
    status=1
  fi
done
for f in examples/*.cpp examples/*.hpp examples/CMakeLists.txt examples/suite.toml; do
  found=0
  for s in "${shown[@]}"; do [[ "$s" == "$f" ]] && found=1; done
  [[ $found -eq 1 ]] || { echo "$doc: does not show $f"; status=1; }
done
[[ $status -eq 0 ]] && echo "docs/extending.md shows ${#shown[@]} files of examples/, each as it is"
exit $status
