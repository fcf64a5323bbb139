#!/usr/bin/env bash
# Parallel scaling of a sweep against the machine's own ceiling (docs/performance.md).
#
#   tools/scaling-benchmark.sh [--backend NAME] [--suite FILE] [--repetitions R] [--tcbench PATH] [--out DIR]
#
# Runs the suite (default suites/scaling.toml) on the OCP back end NAME (default ipopt, solved in worker
# processes; riccati solves in threads; `tcbench run --backend NAME`) in R interleaved rounds (default 5) of three measurements, in an order that rotates
# from round to round:
#   j1    tcbench run --jobs 1
#   j2    tcbench run --jobs 2
#   pair  two independent `tcbench run --jobs 1` side by side (what two cores give two single-job
#         processes: the machine's ceiling for two jobs, measured at the same time as the others)
# Each time is the sweep's own wall time (training, V_inf and the closed loops, as `tcbench run` reports
# it; the report is not included); a pair counts when both of its runs are done (the larger of the two).
# From the medians over the rounds it prints
#   speed-up j1/j2; the ceiling speed-up 2 j1/pair; the ratio of the two (throughput of 2 jobs over that
#   of two independent runs, pair / (2 j2); the target is >= 0.95), also as the median of the ratios
#   within each round (j2 and the pair of one round ran minutes apart); Amdahl's serial fraction s fitted
#   to j1 and j2 (1/S = s + (1 - s)/2), and against the ceiling (the same law with the ceiling's speed-up
#   as the parallel capacity of two cores), both at the mercy of the noise in three medians; the serial
#   fraction measured in the --jobs 1 runs, 1 - (time spent solving) / wall (`tcbench run` prints both);
#   and the speed-up Amdahl projects from the measured s for 8, 16 and 64 cores (solves that scale
#   perfectly: what memory contention costs per process on a machine is what its ceiling shows).
# Run it on an otherwise idle machine: other load shifts j2 and the pair differently.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
backend="ipopt"
suite="$root/suites/scaling.toml"
repetitions=5
tcbench="$root/build/release/tools/tcbench"
out=""

usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --backend) backend="$2"; shift 2 ;;
    --suite) suite="$2"; shift 2 ;;
    --repetitions) repetitions="$2"; shift 2 ;;
    --tcbench) tcbench="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "scaling-benchmark.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[[ -x "$tcbench" ]] || { echo "scaling-benchmark.sh: no tcbench binary at $tcbench (build the release preset)" >&2; exit 2; }
[[ "$repetitions" =~ ^[1-9][0-9]*$ ]] || { echo "scaling-benchmark.sh: --repetitions must be >= 1" >&2; exit 2; }
[[ -n "$out" ]] || out="$root/build/scaling/$backend"
rm -rf "$out"
mkdir -p "$out"

# One `tcbench run`; prints the sweep's wall time in seconds, from its summary line.
sweep_seconds() {
  local dir="$1" jobs="$2"
  "$tcbench" run "$suite" --backend "$backend" --out "$dir" --jobs "$jobs" --no-trajectories 2> "$dir.log" > /dev/null || {
    echo "scaling-benchmark.sh: tcbench run failed, see $dir.log:" >&2; tail -3 "$dir.log" >&2; exit 1; }
  sed -n 's/.* converged, .* errors, \([0-9.]*\) s on .*/\1/p' "$dir.log" | tail -1
}

measure() {  # KIND ROUND -> appends "KIND seconds ROUND" to times.txt
  local kind="$1" r="$2" t a b
  case "$kind" in
    j1) t="$(sweep_seconds "$out/j1-$r" 1)"
        # What the one job spent solving: the rest of its wall time is the sweep's serial part.
        echo "j1_solving $(sed -n 's/.*; \([0-9.]*\) s of solving.*/\1/p' "$out/j1-$r.log" | tail -1) $r" >> "$out/times.txt" ;;
    j2) t="$(sweep_seconds "$out/j2-$r" 2)" ;;
    pair)
      sweep_seconds "$out/pair-$r-a" 1 > "$out/pair-$r-a.t" &
      sweep_seconds "$out/pair-$r-b" 1 > "$out/pair-$r-b.t" &
      wait
      a="$(cat "$out/pair-$r-a.t")"; b="$(cat "$out/pair-$r-b.t")"
      t="$(awk -v a="$a" -v b="$b" 'BEGIN { print (a > b ? a : b) }')" ;;
  esac
  [[ -n "$t" ]] || { echo "scaling-benchmark.sh: no summary line from a $kind run (see $out/*.log)" >&2; exit 1; }
  echo "$kind $t $r" >> "$out/times.txt"
  echo "round $r: $kind $t s" >&2
}

kinds=(j1 j2 pair)
for ((r = 1; r <= repetitions; ++r)); do
  for ((i = 0; i < 3; ++i)); do measure "${kinds[$(((r + i) % 3))]}" "$r"; done
done

awk -v backend="$backend" -v suite="$(basename "$suite")" -v reps="$repetitions" '
  function median(v, n,   i, j, t) {
    for (i = 2; i <= n; ++i) for (j = i; j > 1 && v[j - 1] > v[j]; --j) { t = v[j]; v[j] = v[j - 1]; v[j - 1] = t }
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
  }
  { n[$1]++; t[$1, n[$1]] = $2; at[$1, $3] = $2; round[$3] = 1 }
  END {
    for (k in n) { for (i = 1; i <= n[k]; ++i) v[i] = t[k, i]; m[k] = median(v, n[k]) }
    s2 = m["j1"] / m["j2"]; ceiling = 2 * m["j1"] / m["pair"]; ratio = s2 / ceiling
    # The same ratio within each round (j2 and the pair measured minutes apart, not across rounds).
    k = 0
    for (r in round) if ((("j2", r) in at) && (("pair", r) in at)) pr[++k] = at["pair", r] / (2 * at["j2", r])
    paired = median(pr, k)
    k = 0
    for (r in round) if ((("j1", r) in at) && (("j1_solving", r) in at)) sf[++k] = 1 - at["j1_solving", r] / at["j1", r]
    measured = median(sf, k)
    serial = 2 / s2 - 1
    serial_c = ceiling > 1 ? (1 / s2 - 1 / ceiling) / (1 - 1 / ceiling) : 1
    if (serial < 0) serial = 0
    if (serial_c < 0) serial_c = 0
    printf "| suite | back end | rounds | j1 (s) | j2 (s) | pair (s) | speed-up j1/j2 | ceiling 2 j1/pair | j2 vs ceiling | per round | Amdahl s from j1, j2 | vs ceiling | measured s | 8 cores | 16 cores | 64 cores |\n"
    printf "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
    printf "| %s | %s | %d | %.2f | %.2f | %.2f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.4f |", suite, backend, reps,
           m["j1"], m["j2"], m["pair"], s2, ceiling, ratio, paired, serial, serial_c, measured
    split("8 16 64", cores, " ")
    for (c = 1; c <= 3; ++c) printf " %.1f |", 1 / (measured + (1 - measured) / cores[c])
    printf "\n"
  }' "$out/times.txt" | tee "$out/scaling.md"
