#!/bin/bash
# Vehicle-steps per second of the engine example, an earlier build against this one on the
# same cases, run alternately (best of N, default 3: the shared machine's other load only ever
# slows a run), one thread:
#
#   cargo build --release --example run -p swarmsearch-core
#   bash benches/against.sh /path/to/earlier/examples/run
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
NEW=${NEW:-$here/target/release/examples/run}
OLD=${1:?usage: bash benches/against.sh EARLIER_EXAMPLE_BINARY}
N=${N:-3}
rate() { "$1" "$2" "$3" 1 1 | sed 's/.* \([0-9.e+]*\) vehicle-steps\/s/\1/'; }
echo "| case | replications | earlier, steps/s | this build, steps/s | ratio |"
echo "|---|---|---|---|---|"
while read -r name reps json; do
    o=0; n=0
    for _ in $(seq "$N"); do
        o=$(python3 -c "print(max($o, $(rate "$OLD" "$json" "$reps")))")
        n=$(python3 -c "print(max($n, $(rate "$NEW" "$json" "$reps")))")
    done
    python3 -c "print(f'| $name | $reps | {$o:.3e} | {$n:.3e} | {$n / $o:.2f}x |')"
done <<'CASES'
25-vehicles,0-rocks 100 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096}}
25-vehicles,50-rocks 20 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096},"obstacles":{"count":50}}
25-vehicles,500-rocks 4 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096},"obstacles":{"count":500}}
1000-vehicles,0-rocks 2 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096},"fleet":{"vehicles":1000}}
tracked,25-vehicles 10 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096},"kinematics":{"model":"tracked"}}
steered,25-vehicles 10 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096},"kinematics":{"model":"steered"}}
gps-1m,compass-2deg,25-vehicles 10 {"mission":{"end_when_all_identified":false},"sensor":{"obstacle_radius_m":0.6096},"navigation":{"gps":"gauss-markov","gps_sigma_m":1.0,"compass_noise_deg":2.0}}
CASES
