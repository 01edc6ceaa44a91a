#!/bin/bash
# Instructions per vehicle-step (callgrind: deterministic, unlike timings on a shared machine)
# of the engine example on the performance cases, this build against an earlier one:
#
#   cargo build --release --example run -p swarmsearch-core
#   bash benches/instructions.sh /path/to/earlier/examples/run
#
# Needs valgrind. Rocks and fleets of 1000 run 1-hour missions (callgrind is ~50x slower).
# Then the currents (issue #25), this build only: each current's cost per vehicle-step against
# still water's and whether it meets issue #25's goal of 1.5x (a ratio: a saving in still water
# alone raises it; CURRENTS=0 skips them; an earlier build may not know the [current] section).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
NEW=${NEW:-$here/target/release/examples/run}
OLD=${1:-}
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$1" "$2" "$3" 1 1 2>&1 | awk '/refs:/ {gsub(",", "", $4); print $4}'; }
echo "| case | replications | earlier build | this build | ratio |"
echo "|---|---|---|---|---|"
while read -r name reps json; do
    steps=$("$NEW" "$json" "$reps" 1 1 | sed 's/.*vehicle-steps \([0-9]*\).*/\1/')
    n=$(count "$NEW" "$json" "$reps")
    if [ -n "$OLD" ]; then
        o=$(count "$OLD" "$json" "$reps")
        python3 -c "o, n, s = $o, $n, $steps; print(f'| $name | $reps | {o / s:.1f} | {n / s:.1f} | {o / n:.2f}x |')"
    else
        python3 -c "n, s = $n, $steps; print(f'| $name | $reps | | {n / s:.1f} | |')"
    fi
done <<'CASES'
25-vehicles,0-rocks,4h 10 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096}}
25-vehicles,50-rocks,1h 4 {"mission":{"end_when_all_identified":false,"duration_s":3600},"sensor":{"obstacle_radius_m":0.6096},"obstacles":{"count":50}}
25-vehicles,500-rocks,1h 4 {"mission":{"end_when_all_identified":false,"duration_s":3600},"sensor":{"obstacle_radius_m":0.6096},"obstacles":{"count":500}}
100-vehicles,0-rocks,4h 2 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096},"fleet":{"vehicles":100}}
1000-vehicles,0-rocks,1h 1 {"mission":{"end_when_all_identified":false,"duration_s":3600},"sensor":{"obstacle_radius_m":0.6096},"fleet":{"vehicles":1000}}
tracked,25-vehicles,1h 2 {"mission":{"end_when_all_identified":false,"duration_s":3600},"sensor":{"obstacle_radius_m":0.6096},"kinematics":{"model":"tracked"}}
steered,25-vehicles,1h 2 {"mission":{"end_when_all_identified":false,"duration_s":3600},"sensor":{"obstacle_radius_m":0.6096},"kinematics":{"model":"steered"}}
gauss-markov-gps-1m,compass-2deg,1h 2 {"mission":{"end_when_all_identified":false,"duration_s":3600},"sensor":{"obstacle_radius_m":0.6096},"navigation":{"gps":"gauss-markov","gps_sigma_m":1,"compass_noise_deg":2}}
CASES
[ "${CURRENTS:-1}" = 0 ] && exit 0
echo
echo "| current (25 vehicles, 4 h, 2 replications) | still water | with the current | ratio | goal 1.5x (issue #25) |"
echo "|---|---|---|---|---|"
base='"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096}'
per_step() { local s n; s=$("$NEW" "{$base$1}" 2 1 1 | sed 's/.*vehicle-steps \([0-9]*\).*/\1/'); n=$(count "$NEW" "{$base$1}" 2); python3 -c "print($n / $s)"; }
still=$(per_step "")
while read -r name json; do
    c=$(per_step ",$json")
    python3 -c "a, b = $still, $c; print(f'| $name | {a:.1f} | {b:.1f} | {b / a:.3f}x | {\"met\" if b <= 1.5 * a else \"MISSED\"} |')"
done <<'CURRENTS'
the-machinery-only:cross-shore-1e-6 "current":{"cross_shore_mps":1e-6}
the-machinery-only:longshore-1e-6,sd-1e-6,update-60s "current":{"longshore_mps":1e-6,"sd_mps":1e-6,"update_s":60}
longshore-0.1,steady "current":{"longshore_mps":0.1}
longshore-0.1,sd-0.05,update-60s "current":{"longshore_mps":0.1,"sd_mps":0.05,"update_s":60}
cross-shore-0.1,sd-0.05,update-60s "current":{"cross_shore_mps":0.1,"sd_mps":0.05,"update_s":60}
CURRENTS
