#!/bin/bash
# run.sample_forces = interpolate against solve over every shipped vehicle
# (and the paper's car) with every shipped bump, at 10, 25, 40 and 60 km/h,
# coasting and at constant speed: the largest change of any summary.json
# number (work counters and wall times aside), scaled by the larger of the
# value and its max/min partner, per scenario, worst first.
# Run: make sample-forces-sweep (or bash bench/sample_forces_sweep.sh BUILD_DIR);
# about 4 minutes on 2 cores.
set -eu
build=${1:-build}
bin=$build/bumpsim
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: >"$tmp/all"
for v in "$src"/data/vehicles/*.ini "$src"/data/paper.ini; do
    for b in "$src"/data/bumps/*.ini; do
        for mode in constant coast; do
            name=$(basename "$v" .ini)+$(basename "$b" .ini)+$mode
            args=("$v" "$b" --set run.speeds_kmh=10,25,40,60 --set run.speed_mode=$mode
                  --no-plots --no-series --json)
            "$bin" run "${args[@]}" --set run.sample_forces=solve >"$tmp/s.json" 2>/dev/null ||
                { echo "$name: fails when solved" >>"$tmp/all"; continue; }
            "$bin" run "${args[@]}" --set run.sample_forces=interpolate >"$tmp/i.json" 2>/dev/null ||
                { echo "$name: fails when interpolated" >>"$tmp/all"; continue; }
            python3 - "$tmp/s.json" "$tmp/i.json" "$name" >>"$tmp/all" <<'PY'
import json, sys
def flat(o, p=''):
    if isinstance(o, dict):
        for k, v in o.items():
            yield from flat(v, p + '.' + k)
    elif isinstance(o, list):
        for i, v in enumerate(o):
            yield from flat(v, p + '[%d]' % i)
    else:
        yield p, o
skip = ('wall_s', 'rhs_evals', 'tire_solves', 'belt_solves', 'flat_solves', 'steps', '_per_s')
a = dict(flat(json.load(open(sys.argv[1]))))
b = dict(flat(json.load(open(sys.argv[2]))))
worst, what = 0.0, 'no change'
for k, x in a.items():
    if any(w in k for w in skip):
        continue
    y = b.get(k)
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not isinstance(y, (int, float)):
        if x != y:
            worst, what = float('inf'), '%s: %r against %r' % (k, x, y)
        continue
    scale = abs(x)
    for u, w in (('_max', '_min'), ('_min', '_max')):
        o = a.get(k.replace(u, w)) if u in k else None
        if isinstance(o, (int, float)):
            scale = max(scale, abs(o))
    d = abs(x - y) / max(scale, 1e-12)
    if d > worst:
        worst, what = d, '%s: %r against %r' % (k, x, y)
print('%.2e %s %s' % (worst, sys.argv[3], what))
PY
        done
    done
done
sort -g -r "$tmp/all" | head -20
echo "scenarios: $(wc -l <"$tmp/all")"
