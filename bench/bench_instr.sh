#!/bin/bash
# Instruction counts of issue 13's table, with callgrind (stable on a shared
# machine, where wall-clock is not). Run: make bench-instr
# (or bash bench/bench_instr.sh BUILD_DIR).
set -eu
build=${1:-build}
command -v valgrind >/dev/null || { echo "bench-instr: valgrind missing; run: sudo apt-get install -y valgrind"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# count CMD...: instructions callgrind collects (inside measured_* only when
# the command is bench_instr, the whole process otherwise); the command's
# stdout goes to $tmp/out.
count() {
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$@" >"$tmp/out" 2>"$tmp/err" ||
        { cat "$tmp/err" >&2; exit 1; }
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/err"
}
units() { sed -n 's/.*units \([0-9]*\).*/\1/p' "$tmp/out"; }
measured() { count --toggle-collect='measured_*' "$build/bench_instr" "$@"; }

solve=$(measured solve 360); nsolve=$(units)
window=$(measured window 360); nwindow=$(units)
cross=$(measured cross 360); crossinfo=$(sed 's/^[^(]*//' "$tmp/out")
cross8=$(measured cross 2880)
csv=$(measured csv "$tmp"); ncsv=$(units)
fmt=$(measured format); nfmt=$(units)
run=$(OMP_NUM_THREADS=1 count "$build/bumpsim" run -o "$tmp/run")
# issue 9: the half car's 40 km/h crossing against the quarter car's
q40=$(count --toggle-collect=bs_sim_run "$build/bench_halfcar" quarter)
h40=$(count --toggle-collect=bs_half_sim_run "$build/bench_halfcar" half)
h40ns=$(BENCH_NOSEAT=1 count --toggle-collect=bs_half_sim_run "$build/bench_halfcar" half)

awk -v solve="$solve" -v nsolve="$nsolve" -v window="$window" -v nwindow="$nwindow" -v cross="$cross" -v cross8="$cross8" \
    -v csv="$csv" -v ncsv="$ncsv" -v fmt="$fmt" -v nfmt="$nfmt" -v run="$run" \
    -v info="$crossinfo" -v q40="$q40" -v h40="$h40" -v h40ns="$h40ns" 'BEGIN {
    printf "%-58s %14s %s\n", "what (callgrind, instructions)", "count", "goal (issue 13)"
    printf "%-58s %14.0f %s\n", "warm belt solve, N = 360, paper bump (per solve)", solve / nsolve, "<= 10 k"
    printf "%-58s %14.0f\n", "  every solve with the bump in the window (per solve)", window / nwindow
    printf "%-58s %14.0f %s\n", "one 40 km/h crossing, quarter car, belt, no files", cross, "<= 15 M"
    printf "%-58s %14.0f\n", "  the same crossing at N = 2880", cross8
    printf "%-58s %14.2f %s\n", "  ratio N = 2880 / N = 360", cross8 / cross, "<= 4"
    printf "%-58s %14.0f %s\n", "bumpsim run (default, with its files)", run, "<= 120 M"
    printf "%-58s %14.0f\n", "  series CSV, per row (13 columns)", csv / 2 / ncsv
    printf "%-58s %14.0f\n", "  bs_format_number, per number", fmt / nfmt
    printf "%-58s %14.0f\n", "half car, 40 km/h, belt front and rear, no seat", h40ns
    printf "%-58s %14.2f %s\n", "  ratio to the quarter car (issue 9)", h40ns / q40, "<= 2"
    printf "%-58s %14.0f\n", "  with a 4-DOF seated driver", h40
    printf "%-58s %14.2f\n", "  ratio to the quarter car", h40 / q40
    printf "crossing at N = 360: %s\n", info
}'
