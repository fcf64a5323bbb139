#!/usr/bin/env bash
# What a user of the installed package does (docs/extending.md), checked: install tcbench from BUILD
# (default build/release) into a temporary prefix, build examples/ against it with nothing but
# find_package(tcbench), run the example's suite and check that its report, certificates and horizons
# list the user's system "pendulum" and strategy "scaled-lqr" beside the built-ins, and that the
# installed stock tcbench lists neither; then tools/check-out-of-tree.sh builds and checks the held-out
# project tests/out_of_tree against the same prefix. Part of the README's test command, so CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}

work=$(mktemp -d "${TMPDIR:-/tmp}/tcbench-example.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

fail() {
  echo "check-example: $*" >&2
  exit 1
}

echo "== install $build into a temporary prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in lib/cmake/tcbench/tcbenchConfig.cmake lib/cmake/tcbench/tcbenchConfigVersion.cmake \
         include/tcbench/systems/autodiff_system.hpp include/tcbench/cli/main.hpp include/tcbench/version.hpp \
         bin/tcbench; do
  [[ -e "$prefix/$f" ]] || fail "the install has no $f"
done
# The installed headers are exactly the public ones (lib/include) and the generated version.hpp: none
# of lib/internal or lib/src, which may change without notice.
installed=$(cd "$prefix/include" && find tcbench -name '*.hpp' | LC_ALL=C sort)
public=$( (cd lib/include && find tcbench -name '*.hpp'; echo tcbench/version.hpp) | LC_ALL=C sort)
[[ "$installed" == "$public" ]] || fail "the installed headers are not the public ones: $(diff <(echo "$public") \
  <(echo "$installed") | grep '^[<>]' | tr '\n' ' ')"
echo "== each of the $(wc -l <<<"$installed") installed headers compiles on its own"
# A user may include any one of them alone; -fsyntax-only: parsing and instantiation, no code.
# shellcheck disable=SC2016
xargs -P2 -I{} sh -c 'printf "#include <%s>\n" "$1" | c++ -std=c++20 -fsyntax-only -Wall -Wextra -Werror \
  -isystem /usr/include/eigen3 -I"$2/include" -x c++ - || { echo "check-example: $1 does not compile on its own" >&2; exit 255; }' \
  _ {} "$prefix" <<<"$installed"

echo "== build examples/ against the installed package only"
# Warnings are errors, as in tcbench's own build: this is the code docs/extending.md shows a user.
cmake -S examples -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror" > "$work/configure.log" \
  || { cat "$work/configure.log"; fail "configuring examples/ failed"; }
start=$(date +%s.%N)
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; fail "building examples/ failed"; }
echo "built in $(printf '%.1f' "$(bc <<<"$(date +%s.%N) - $start")") s"

echo "== run examples/suite.toml"
start=$(date +%s)
"$work/build/my-tcbench" run examples/suite.toml --out "$work/out" --quiet
echo "ran in $(( $(date +%s) - start )) s"

report=$work/out/report.md
grep -q '^## System `pendulum`' "$report" || fail "report.md has no section for system pendulum"
grep -q 'scaled-lqr' "$report" || fail "report.md does not list strategy scaled-lqr"
grep -q '^pendulum,scaled-lqr,scaled-lqr,' "$work/out/certificates.csv" || fail "certificates.csv has no pendulum/scaled-lqr row"
# Its certificate is the honest one docs/extending.md shows: a horizon, and every check passed
# (columns horizon, horizon_source in quotes, checks_passed).
grep -q '^pendulum,scaled-lqr,scaled-lqr,[0-9][0-9]*,"[^"]*",true,' "$work/out/certificates.csv" \
  || fail "the pendulum/scaled-lqr certificate has no horizon or a failed check"
# ... and tcbench's audit backs its horizon (horizon_audit, after bound, bound_set, auto_options).
grep -q '^pendulum,scaled-lqr,scaled-lqr,[0-9][0-9]*,"[^"]*",true,,"[^"]*","[^"]*",[^,]*,passed,' \
  "$work/out/certificates.csv" || fail "the pendulum/scaled-lqr horizon is not backed by tcbench's audit"
grep -q '^pendulum,scaled-lqr,scaled-lqr,' "$work/out/horizons.csv" || fail "horizons.csv has no pendulum/scaled-lqr row"
# Captured first, then matched: under pipefail `list | grep -q` fails at random when grep exits at its
# first match before `list` has written everything (SIGPIPE, status 141).
user_list=$("$work/build/my-tcbench" list)
stock_list=$("$prefix/bin/tcbench" list)
grep -q '^  pendulum ' <<<"$user_list" || fail "my-tcbench list does not list pendulum"
if grep -q -e pendulum -e scaled-lqr <<<"$stock_list"; then fail "the stock tcbench lists the example's additions"; fi
echo "example OK: pendulum and scaled-lqr in report.md, certificates.csv and horizons.csv"

# The held-out project (tests/out_of_tree), against the same installed package: examples/ is the code
# the docs show, so passing it proves little about a user's plant; this one the docs never show.
bash tools/check-out-of-tree.sh "$prefix"
