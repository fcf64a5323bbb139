#!/usr/bin/env bash
# Fails when a shell script of the repository pipes into a reader that may exit before the writer is
# done (grep -q/-m/-l, head). Under `set -o pipefail` such a pipeline fails at random: the writer gets
# SIGPIPE (status 141) whenever the reader exits first: tcbench's list output piped into a quiet grep
# for orbital failed 42 of 200 times on an idle machine. Capture the output first, then match it.
# Usage: early_exit_pipelines.sh SOURCE_DIR
set -euo pipefail
cd "${1:?usage: $0 SOURCE_DIR}"

# Scripts: every *.sh, and every file under .ci/ and tools/ whose first line is a bash shebang.
scripts=()
while IFS= read -r f; do
  case "$f" in
    *.sh) scripts+=("$f") ;;
    .ci/*|tools/*)
      first=$(sed -n 1p "$f")
      [[ "$first" == '#!'*bash* ]] && scripts+=("$f") ;;
  esac
done < <(git ls-files 2>/dev/null || find . -type f -printf '%P\n')

pattern='\|[[:space:]]*(grep[[:space:]]+([^|]*[[:space:]])?-([a-zA-Z]*[qlm][a-zA-Z]*|-quiet|-silent|-max-count|-files-with-matches)|head([[:space:]]|$))'
found=0
for f in "${scripts[@]}"; do
  # Comment lines may quote the bad pattern (as this file does).
  hits=$(grep -nE "$pattern" "$f" | grep -vE '^[0-9]+:[[:space:]]*#' || true)
  if [[ -n "$hits" ]]; then
    while IFS= read -r line; do echo "$f:$line"; done <<<"$hits"
    found=1
  fi
done
if [[ $found -ne 0 ]]; then
  echo "early_exit_pipelines: the lines above pipe into a reader that may exit early; capture first, then match" >&2
  exit 1
fi
echo "early_exit_pipelines: ${#scripts[@]} scripts checked, none pipes into an early-exiting reader"
