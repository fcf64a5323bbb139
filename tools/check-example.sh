#!/usr/bin/env bash
# What a user of the installed package does (docs/extending.md), checked: install tcbench from BUILD
# (default build/release) into a temporary prefix, build examples/ against it with nothing but
# find_package(tcbench), run the example's suite and check that its report, certificates and horizons
# list the user's system "pendulum" and strategy "scaled-lqr" beside the built-ins, and that the
# installed stock tcbench lists neither. Part of the README's test command, so CI runs it.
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
# Private headers stay private.
[[ ! -e "$prefix/include/tcbench/io/toml_reader.hpp" && ! -e "$prefix/include/tcbench/io/process.hpp" ]] \
  || fail "a private header was installed"

echo "== build examples/ against the installed package only"
cmake -S examples -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" \
  || { cat "$work/configure.log"; fail "configuring examples/ failed"; }
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; fail "building examples/ failed"; }

echo "== run examples/suite.toml"
start=$(date +%s)
"$work/build/my-tcbench" run examples/suite.toml --out "$work/out" --quiet
echo "ran in $(( $(date +%s) - start )) s"

report=$work/out/report.md
grep -q '^## System `pendulum`' "$report" || fail "report.md has no section for system pendulum"
grep -q 'scaled-lqr' "$report" || fail "report.md does not list strategy scaled-lqr"
grep -q '^pendulum,scaled-lqr,scaled-lqr,' "$work/out/certificates.csv" || fail "certificates.csv has no pendulum/scaled-lqr row"
grep -q '^pendulum,scaled-lqr,scaled-lqr,' "$work/out/horizons.csv" || fail "horizons.csv has no pendulum/scaled-lqr row"
# Captured first, then matched: under pipefail `list | grep -q` fails at random when grep exits at its
# first match before `list` has written everything (SIGPIPE, status 141).
user_list=$("$work/build/my-tcbench" list)
stock_list=$("$prefix/bin/tcbench" list)
grep -q '^  pendulum ' <<<"$user_list" || fail "my-tcbench list does not list pendulum"
if grep -q -e pendulum -e scaled-lqr <<<"$stock_list"; then fail "the stock tcbench lists the example's additions"; fi
echo "example OK: pendulum and scaled-lqr in report.md, certificates.csv and horizons.csv"
