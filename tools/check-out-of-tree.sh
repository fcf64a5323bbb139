#!/usr/bin/env bash
# A held-out user project (tests/out_of_tree: a forced Van der Pol plant and a strategy of its own,
# none of them in tcbench or examples/) built against an installed tcbench and used as its author
# would: list, a suite with the minimal-horizon search at two lengths, sharding and merge, a model
# bug, a main that forgets its workers, resuming after a new release. Each check is a finding of a
# user who tried exactly this and must not come back: defaults of another plant, horizons that do not
# say what they rest on, slow counted as failed, workers that drift from their parent, a NaN nobody
# names, no provenance, messages of the stock binary.
# Usage: check-out-of-tree.sh PREFIX   (an installed tcbench, e.g. the one tools/check-example.sh makes)
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${1:?usage: $0 PREFIX}
src=$PWD/tests/out_of_tree

work=$(mktemp -d "${TMPDIR:-/tmp}/tcbench-out-of-tree.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() {
  echo "check-out-of-tree: $*" >&2
  exit 1
}
# Runs a command that must fail with status $1; its stderr in $work/err.
expect_status() {
  local want=$1
  shift
  local got=0
  "$@" > "$work/out" 2> "$work/err" || got=$?
  [[ $got -eq $want ]] || { cat "$work/out" "$work/err" >&2; fail "'$*' exited $got, expected $want"; }
}
has() { grep -q -e "$2" "$1" || { echo "--- $1:" >&2; cat "$1" >&2; fail "$1 lacks: $2"; }; }
lacks() { if grep -q -e "$2" "$1"; then grep -n -e "$2" "$1" >&2; fail "$1 has: $2"; fi; }

echo "== build tests/out_of_tree against $prefix"
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" \
  || { cat "$work/configure.log"; fail "configuring the project failed"; }
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; fail "building the project failed"; }
vdp=$work/build/vdp-tcbench
partial=$work/build/vdp-tcbench-partial
