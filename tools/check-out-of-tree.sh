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

echo "== list: defaults of this plant, not orbital's"
"$vdp" list > "$work/list"
has "$work/list" '^  van-der-pol '
has "$work/list" 'lyapunov-quadratic'
has "$work/list" 'auto ('
lacks "$work/list" '0\.12'

echo "== the suite at 150 and at 300 steps"
sed 's/^steps = 150$/steps = 300/' "$src/suite.toml" > "$work/suite300.toml"
"$vdp" run "$src/suite.toml" --out "$work/s150" --quiet
"$vdp" run "$work/suite300.toml" --out "$work/s300" --quiet
# Horizons say what they rest on; no certificate measured on orbital's Omega.
has "$work/s150/certificates.csv" 'bound_set'
lacks "$work/s150/certificates.csv" '0\.12, 0\.12'
# A minimal horizon that changes with the steps is flagged at the shorter length.
python3 - "$work/s150/horizons.csv" "$work/s300/horizons.csv" <<'PY' || fail "a minimal horizon changed with steps without steps_limited"
import csv, sys
def rows(p):
    return {(r["system"], r["terminal"], r["x0_index"]): r for r in csv.DictReader(open(p))}
a, b = rows(sys.argv[1]), rows(sys.argv[2])
bad = [k for k in a if k in b and a[k]["empirical_horizon"] != b[k]["empirical_horizon"]
       and a[k].get("steps_limited") != "true"]
for k in bad: print("changed without a flag:", k, a[k]["empirical_horizon"], "->", b[k]["empirical_horizon"])
sys.exit(1 if bad else 0)
PY
lacks "$work/s150/report.md" '†'

echo "== shards and merge"
for k in 1 2; do "$vdp" run "$src/suite.toml" --shard "$k/2" --out "$work/shard-$k" --quiet; done
"$vdp" merge "$work/shard-1" "$work/shard-2" --out "$work/merged" --quiet
"$vdp" compare "$work/s150" "$work/merged" > "$work/compare.txt" || { cat "$work/compare.txt"; fail "merged shards differ"; }

echo "== provenance"
has "$work/s150/environment.json" '"program": "vdp-tcbench"'
has "$work/s150/environment.json" '"executable_build_id"'
expect_status 2 env VDP_TCBENCH_VERSION=2.0.0 "$vdp" run "$src/suite.toml" --out "$work/s150" --resume --quiet
has "$work/err" 'vdp-tcbench 1.0.0'

echo "== a main that forgets its workers"
expect_status 2 "$partial" run "$src/suite.toml" --out "$work/partial" --quiet
has "$work/err" 'TCBENCH_MAIN(setup)'
[[ ! -e "$work/partial/results.csv" ]] || fail "the refused sweep wrote results"

echo "== a model bug is named"
expect_status 2 "$vdp" run "$src/broken.toml" --out "$work/broken" --quiet
has "$work/err" 'broken.toml:9'
has "$work/err" 'in x1 at x = \[2, 0\]'
expect_status 0 "$vdp" simulate --system van-der-pol-broken --terminal none --horizon 5 --x0 1.5,2 --steps 20
has "$work/out" 'non-finite model: f(x, u) is nan in x1'

echo "== the command line is this program's"
expect_status 2 "$vdp" simulate --system van-der-poll --terminal none --horizon 5 --x0 1,0
has "$work/err" "^vdp-tcbench: unknown system 'van-der-poll' (did you mean 'van-der-pol'?)"
expect_status 2 "$vdp" simulate --system van-der-pol --terminal none --horizon 5 --x0 1
has "$work/err" '1 entry'
expect_status 2 "$vdp" simulate --system van-der-pol --terminal none --horizon 5 --x0 4,0
has "$work/err" 'x1 = 4 must lie in \[-3, 3\]'
"$vdp" train --system van-der-pol --terminal lyapunov-quadratic --save "$work/cost.json" > /dev/null
expect_status 0 "$vdp" simulate --terminal-file "$work/cost.json" --horizon 5 --x0 1,0

echo "out-of-tree OK: a Van der Pol plant and lyapunov-quadratic, built against the installed package"
