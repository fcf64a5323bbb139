#!/usr/bin/env bash
# A held-out user project (tests/out_of_tree: a forced Van der Pol plant and a strategy of its own,
# none of them in tcbench or examples/) built against an installed tcbench and used as its author
# would: list, a suite with the minimal-horizon search at two lengths, sharding and merge, a model
# bug, a main that forgets its workers, resuming after a new release, a trained cost kept in a file.
# Each check is a finding of a user who tried exactly this and must not come back: defaults of
# another plant, horizons that do not say what they rest on, slow loops counted as failed, workers
# that lack the program's registrations, a NaN nobody names, no provenance, messages of the stock
# binary (its name, no did-you-mean, 0-based components, bad plurals).
# Usage: check-out-of-tree.sh PREFIX   (an installed tcbench, e.g. the one tools/check-example.sh makes)
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${1:?usage: $0 PREFIX}
src=$PWD/tests/out_of_tree
start=$(date +%s)

work=$(mktemp -d "${TMPDIR:-/tmp}/tcbench-out-of-tree.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() {
  echo "check-out-of-tree: $*" >&2
  exit 1
}
# Runs a command that must exit with status $1; its stdout in $work/out, its stderr in $work/err.
expect_status() {
  local want=$1
  shift
  local got=0
  "$@" > "$work/out" 2> "$work/err" || got=$?
  [[ $got -eq $want ]] || { cat "$work/out" "$work/err" >&2; fail "'$*' exited $got, expected $want"; }
}
# has FILE TEXT / lacks FILE TEXT: TEXT is a fixed string; has_re / lacks_re take a basic regex.
show() { echo "--- $1:" >&2; cat "$1" >&2; }
has() { grep -q -F -e "$2" "$1" || { show "$1"; fail "$1 lacks: $2"; }; }
has_re() { grep -q -e "$2" "$1" || { show "$1"; fail "$1 lacks a match of: $2"; }; }
lacks() { if grep -q -F -e "$2" "$1"; then grep -n -F -e "$2" "$1" >&2; fail "$1 has: $2"; fi; }
lacks_re() { if grep -q -e "$2" "$1"; then grep -n -e "$2" "$1" >&2; fail "$1 has a match of: $2"; fi; }

# csv_select FILE COLUMN...: the named columns of every row, tab-separated. A small CSV reader
# (quoted fields with commas and doubled quotes; no newlines inside fields), in POSIX awk because
# Debian's default awk is mawk; a column that the header lacks is an error, not an empty field.
csv_select() {
  local file=$1
  shift
  awk -v cols="$*" '
    function split_csv(s, out,   n, i, c, q, cur) {
      n = 0; q = 0; cur = ""
      for (i = 1; i <= length(s); i++) {
        c = substr(s, i, 1)
        if (q) {
          if (c == "\"" && substr(s, i + 1, 1) == "\"") { cur = cur "\""; i++ }
          else if (c == "\"") q = 0
          else cur = cur c
        } else if (c == "\"") q = 1
        else if (c == ",") { out[++n] = cur; cur = "" }
        else cur = cur c
      }
      out[++n] = cur
      return n
    }
    NR == 1 {
      n = split_csv($0, head); m = split(cols, want, " ")
      for (j = 1; j <= m; j++) {
        at[j] = 0
        for (i = 1; i <= n; i++) if (head[i] == want[j]) at[j] = i
        if (!at[j]) { print FILENAME ": no column " want[j] > "/dev/stderr"; bad = 1; exit 1 }
      }
      next
    }
    {
      split_csv($0, f); line = f[at[1]]
      for (j = 2; j <= m; j++) line = line "\t" f[at[j]]
      print line
    }
    END { if (bad) exit 1 }' "$file"
}

echo "== build tests/out_of_tree against $prefix"
# Warnings are errors here, as in tcbench's own build: the held-out code is what docs/extending.md
# teaches a user to write, and the installed headers must compile cleanly in a user's project.
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror" > "$work/configure.log" \
  || { cat "$work/configure.log"; fail "configuring the project failed"; }
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; fail "building the project failed"; }
vdp=$work/build/vdp-tcbench
partial=$work/build/vdp-tcbench-partial
stock=$prefix/bin/tcbench

echo "== list: the program's additions, with defaults of this plant, not orbital's"
expect_status 0 "$vdp" list
cp "$work/out" "$work/list"
has_re "$work/list" '^  van-der-pol  .*\[version 1\.0\]'
has_re "$work/list" '^  lyapunov-quadratic '
has "$work/list" 'omega=auto (auto: '
# orbital's Omega (the seed paper's omega = 0.12) must not be anyone's default any more.
lacks_re "$work/list" 'omega=0\.12'

echo "== the suite at 150 and at 300 steps"
sed 's/^steps = 150$/steps = 300/' "$src/suite.toml" > "$work/suite300.toml"
if cmp -s "$src/suite.toml" "$work/suite300.toml"; then fail "suite.toml has no line 'steps = 150' to lengthen"; fi
"$vdp" run "$src/suite.toml" --out "$work/s150" --quiet
"$vdp" run "$work/suite300.toml" --out "$work/s300" --quiet

# Every horizon says what it rests on, and the Omega of lqr and lyapunov-quadratic is the one `auto`
# chose for this plant (recorded in auto_options), so that the report may rank them.
csv_select "$work/s150/certificates.csv" terminal horizon bound bound_set auto_options checks_passed \
  horizon_audit > "$work/certificates.tsv"
awk -F'\t' '
  { rows++ }
  $2 != "" && ($3 == "" || $4 == "") { print $1 ": a horizon without its bound or set"; bad = 1 }
  $1 == "lqr" || $1 == "lyapunov-quadratic" {
    set = $4; sub(/^Omega = \[-/, "", set); sub(/,.*/, "", set)
    auto = $5; if (!sub(/.*omega = /, "", auto)) auto = ""; sub(/;.*/, "", auto)
    if (auto == "" || set + 0 <= 0 || (set - auto) / auto > 1e-5 || (auto - set) / auto > 1e-5) {
      print $1 ": bound_set \"" $4 "\" is not the auto omega \"" $5 "\""; bad = 1
    }
    seen[$1] = 1
  }
  $1 == "lyapunov-quadratic" && ($2 == "" || $6 != "true" || $7 != "passed") {
    print "lyapunov-quadratic: no horizon, a failed check or a horizon not backed (horizon \"" $2 \
      "\", checks_passed " $6 ", horizon_audit " $7 ")"; bad = 1
  }
  END {
    if (!seen["lqr"] || !seen["lyapunov-quadratic"]) { print "no lqr or lyapunov-quadratic row"; bad = 1 }
    exit bad
  }' "$work/certificates.tsv" || { show "$work/s150/certificates.csv"; fail "certificates.csv: see above"; }
has_re "$work/s150/report.md" 'seed Thm 5, reading B, constants on Omega = [^(]*(`lqr`, `lyapunov-quadratic`)'

# Slow loops are not failures: at 150 steps `none` has loops still falling geometrically above its
# minimal horizon (results.csv's slow), and they must neither break its monotonicity (no "violated",
# no "†") nor hide that more steps lower the answer: a minimal horizon that changes at 300 steps must
# be flagged steps_limited at 150. The suite is tuned so that one does; if none changes, this part
# checks nothing and says so.
csv_select "$work/s150/results.csv" terminal x0_index horizon slow > "$work/results150.tsv"
csv_select "$work/s150/horizons.csv" terminal x0_index min_horizon steps_limited monotonicity > "$work/h150.tsv"
csv_select "$work/s300/horizons.csv" terminal x0_index min_horizon > "$work/h300.tsv"
awk -F'\t' '
  FILENAME == ARGV[1] { longer[$1 "/" $2] = $3; next }
  FILENAME == ARGV[2] { if ($4 == "true") slow[$1 "/" $2] = slow[$1 "/" $2] " " $3; next }
  {
    k = $1 "/" $2
    if ($5 == "violated") { print k ": monotonicity violated"; bad = 1 }
    n = split(slow[k], hs, " ")
    for (i = 1; i <= n; i++) if (hs[i] + 0 > $3 + 0) slow_above++
    if (!(k in longer)) { print k ": missing at 300 steps"; bad = 1; next }
    if (longer[k] != $3) {
      changed++
      if ($4 != "true") { print k ": minimal horizon " $3 " at 150 steps, " longer[k] " at 300, not steps_limited"; bad = 1 }
    }
  }
  END {
    if (!slow_above) { print "no slow loop above a minimal horizon at 150 steps: suite.toml no longer tests it"; bad = 1 }
    if (!changed) { print "no minimal horizon changes at 300 steps: suite.toml no longer tests steps_limited"; bad = 1 }
    exit bad
  }' "$work/h300.tsv" "$work/results150.tsv" "$work/h150.tsv" \
  || { show "$work/s150/horizons.csv"; show "$work/s300/horizons.csv"; fail "horizons.csv: see above"; }
lacks "$work/s150/report.md" '†'
has "$work/s150/report.md" '`‡`: more closed-loop steps could lower it'

echo "== shards and merge"
for k in 1 2; do "$vdp" run "$src/suite.toml" --shard "$k/2" --out "$work/shard-$k" --quiet; done
expect_status 0 "$vdp" merge "$work/shard-1" "$work/shard-2" --out "$work/merged"
expect_status 0 "$vdp" compare "$work/s150" "$work/merged"
has "$work/merged/shard.json" '"program": "vdp-tcbench"'
# Shards of two releases of the program are not merged.
VDP_TCBENCH_VERSION=2.0.0 "$vdp" run "$src/suite.toml" --shard 2/2 --out "$work/shard-2-v2" --quiet
expect_status 2 "$vdp" merge "$work/shard-1" "$work/shard-2-v2" --out "$work/mixed"
has "$work/err" "vdp-tcbench: $work/shard-2-v2 was written by vdp-tcbench 2.0.0, $work/shard-1 by vdp-tcbench 1.0.0"
[[ ! -e "$work/mixed" ]] || fail "the refused merge wrote $work/mixed"

echo "== provenance"
expect_status 0 "$vdp" --version
has "$work/out" 'vdp-tcbench 1.0.0 (tcbench '
for f in environment.json shard.json; do
  has "$work/s150/$f" '"program": "vdp-tcbench"'
  has "$work/s150/$f" '"program_version": "1.0.0"'
done
has "$work/s150/environment.json" "\"executable\": \"$vdp\""
has_re "$work/s150/environment.json" '"executable_build_id": "[0-9a-f]\{8,\}"'
# The sweep ran in worker processes (they knew the plant; the partial main below shows the opposite).
has_re "$work/s150/environment.json" '"worker_processes": [1-9]'
# A new release must not resume (and so mix rows with) what the old one wrote, nor touch it.
cp "$work/s150/results.csv" "$work/results-before.csv"
expect_status 2 env VDP_TCBENCH_VERSION=2.0.0 "$vdp" run "$src/suite.toml" --out "$work/s150" --resume --quiet
has "$work/err" "vdp-tcbench: $work/s150 was written by vdp-tcbench 1.0.0, not by this vdp-tcbench 2.0.0"
cmp -s "$work/results-before.csv" "$work/s150/results.csv" || fail "the refused --resume changed results.csv"

echo "== a main that forgets its workers"
expect_status 2 "$partial" run "$src/suite.toml" --out "$work/partial" --quiet
has "$work/err" "vdp-tcbench-partial: the sweep's worker processes lack system 'van-der-pol', system 'van-der-pol-broken' and strategy 'lyapunov-quadratic', which this program registered"
has "$work/err" 'TCBENCH_MAIN(setup)'
[[ ! -e "$work/partial" ]] || fail "the refused sweep wrote $work/partial"

echo "== a model bug is named: function, point, 1-based component"
bad_line=$(grep -n -F '[2.0, 0.0]]' "$src/broken.toml")
bad_line=${bad_line%%:*}
expect_status 2 "$vdp" run "$src/broken.toml" --out "$work/broken" --quiet
has "$work/err" "vdp-tcbench: $src/broken.toml:$bad_line:"
has "$work/err" "the model of system 'van-der-pol-broken' is not finite at this initial state: f(x, u) is nan in x1 at x = [2, 0], u = [0]"
[[ ! -e "$work/broken" ]] || fail "the refused suite wrote $work/broken"
# Without that state the suite runs, and its loop from [1.5, 2] meets the NaN inside a solve.
sed -e 's/^initial_states = \[\[1.5, 2.0\],$/initial_states = [[1.5, 2.0]]/' -e '/^ *\[2.0, 0.0\]\]$/d' \
  "$src/broken.toml" > "$work/broken1.toml"
"$vdp" run "$work/broken1.toml" --out "$work/broken1" --quiet
has_re "$work/broken1/results.csv" 'non-finite model: f(x, u) is nan in x1 at x = \[1\.9[0-9.]*, [-0-9.e]*\], u = \[[-0-9.e]*\] (in the solve at step 0)'
expect_status 0 "$vdp" simulate --system van-der-pol-broken --terminal none --horizon 5 --x0 1.5,2 --steps 20
has_re "$work/out" 'non-finite model: f(x, u) is nan in x1 at x = \[1\.9'

echo "== the command line is this program's"
expect_status 2 "$vdp" simulate --system van-der-poll --terminal none --horizon 5 --x0 1,0
has "$work/err" "vdp-tcbench: unknown system 'van-der-poll' (did you mean 'van-der-pol'?)"
expect_status 2 "$vdp" simulate --system van-der-pol --terminal lyapunov-quadratc --horizon 5 --x0 1,0
has "$work/err" "vdp-tcbench: unknown terminal strategy 'lyapunov-quadratc' (did you mean 'lyapunov-quadratic'?)"
expect_status 2 "$vdp" simulat
has "$work/err" "vdp-tcbench: unknown command 'simulat' (did you mean 'simulate'?)"
expect_status 2 "$vdp" simulate --system van-der-pol --terminal none --horizon 5 --x0 1
has "$work/err" "vdp-tcbench: --x0 has 1 entry, system 'van-der-pol' has 2 states"
expect_status 2 "$vdp" simulate --system van-der-pol --terminal none --horizon 5 --x0 1,0,2
has "$work/err" "vdp-tcbench: --x0 has 3 entries, system 'van-der-pol' has 2 states"
expect_status 2 "$vdp" simulate --system van-der-pol --terminal none --horizon 5 --x0 0,4
has "$work/err" "vdp-tcbench: --x0 [0,4] is outside the state box X: x2 = 4 must lie in [-3, 3]"
expect_status 2 "$vdp" simulate --system van-der-pol --terminal lyapunov-quadratic --set rh=3 --horizon 5 --x0 1,0
has "$work/err" "vdp-tcbench: strategy 'lyapunov-quadratic' has no option 'rh' (valid: rho, omega, samples, refine, seed)"
expect_status 0 "$vdp" --help
has_re "$work/out" '^vdp-tcbench: terminal-cost strategies'

echo "== a trained cost kept in a file"
expect_status 0 "$vdp" train --system van-der-pol --terminal lyapunov-quadratic --save "$work/cost.json"
expect_status 0 "$vdp" simulate --terminal-file "$work/cost.json" --horizon 5 --x0 1,0
has_re "$work/out" "^van-der-pol with terminal 'lyapunov-quadratic' at N = 5"
# The stock binary knows neither the plant nor the strategy, and says which it lacks.
expect_status 2 "$stock" simulate --terminal-file "$work/cost.json" --horizon 5 --x0 1,0
has "$work/err" "tcbench: $work/cost.json: field 'strategy.name': unknown terminal strategy 'lyapunov-quadratic'"

echo "out-of-tree OK in $(( $(date +%s) - start )) s: a Van der Pol plant and lyapunov-quadratic, built against the installed package"
