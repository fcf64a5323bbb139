#!/usr/bin/env bash
# The per-step effect of tcbench's malloc settings (docs/allocation.md): `tcbench simulate` (orbital,
# lqr, N = 40, 150 steps) alternately with TCBENCH_MALLOC=default and tuned, R rounds, the order
# swapped every round (default tuned, tuned default, ...) so that a change of the machine's load hits
# both alike. Prints every run, then the medians over the rounds of the per-step solve time (wall and
# CPU, the medians `simulate --json` reports) and the ratio tuned / default; checks that both give
# the same closed-loop cost (the settings must not change the numbers).
#
#   tools/allocation-benchmark.sh [--rounds R] [--binary PATH] [--horizon N] [--x0 X0]
#
# Defaults: 5 rounds, build/release/tools/tcbench, N = 40, x0 = 0.4,-0.4,0,0. Exit status 1 when the
# costs differ.
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=5
binary=build/release/tools/tcbench
horizon=40
x0=0.4,-0.4,0,0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --binary) binary="$2"; shift 2 ;;
    --horizon) horizon="$2"; shift 2 ;;
    --x0) x0="$2"; shift 2 ;;
    *) echo "allocation-benchmark.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

# One JSON field of simulate's one-line output.
field() { grep -o "\"$1\":[^,}]*" <<<"$2" | cut -d: -f2; }
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

declare -A wall cpu cost
run() {  # run SETTING: one closed loop, its per-step medians appended to the SETTING lists
  local out
  out=$(TCBENCH_MALLOC="$1" "$binary" simulate --system orbital --terminal lqr -N "$horizon" --x0 "$x0" --json)
  local w c k
  w=$(field solve_time_median_s "$out"); c=$(field solve_cpu_median_s "$out"); k=$(field closed_loop_cost "$out")
  printf '%-8s wall %.3f ms  cpu %.3f ms  cost %s\n' "$1" "$(bc -l <<<"$w * 1000")" "$(bc -l <<<"$c * 1000")" "$k"
  wall[$1]+="$w "; cpu[$1]+="$c "; cost[$1]="$k"
}

for ((r = 0; r < rounds; r++)); do
  if ((r % 2 == 0)); then run default; run tuned; else run tuned; run default; fi
done

med() { tr ' ' '\n' <<<"$1" | grep . | median; }
wd=$(med "${wall[default]}"); wt=$(med "${wall[tuned]}")
cd_=$(med "${cpu[default]}"); ct=$(med "${cpu[tuned]}")
echo
printf 'per-step solve time, median of %d rounds (N = %d):\n' "$rounds" "$horizon"
printf '  wall: default %.3f ms, tuned %.3f ms, tuned/default %.3f\n' "$(bc -l <<<"$wd*1000")" "$(bc -l <<<"$wt*1000")" "$(bc -l <<<"$wt/$wd")"
printf '  cpu:  default %.3f ms, tuned %.3f ms, tuned/default %.3f\n' "$(bc -l <<<"$cd_*1000")" "$(bc -l <<<"$ct*1000")" "$(bc -l <<<"$ct/$cd_")"
if [[ "${cost[default]}" != "${cost[tuned]}" ]]; then
  echo "closed-loop costs differ: default ${cost[default]}, tuned ${cost[tuned]}" >&2
  exit 1
fi
echo "closed-loop cost identical: ${cost[tuned]}"
