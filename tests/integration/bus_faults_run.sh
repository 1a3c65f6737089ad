#!/usr/bin/env bash
# The fault decorator wired into the processes (issue 8): a scenario's [bus_faults] drops the plant's
# magnetometer PDOs at random; the run completes, every injected drop is in faults-plantd.csv, and the
# flight software closed exactly one cycle on its deadline per dropped frame; the scenario's plant
# sensor fault is in faults-plant.csv with its start and end. A misspelt [bus_faults] key fails the
# scenario with one line naming it.
#   usage: bus_faults_run.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

"$bin/adcs-bench" run "$src/tests/integration/data/jnanam-bus-faults.toml" --bus udp --clock lockstep \
  --out "$out/run" --duration 10 --quiet
drops=$(grep -c ',drop,send,' "$out/run/faults-plantd.csv")
closed=$(grep -o '"deadline_misses": [0-9]*' "$out/run/fsw.json" | grep -o '[0-9]*$')
echo "bus_faults_run: $drops magnetometer frames dropped, $closed cycles closed on the deadline"
[[ "$drops" -gt 0 ]]
[[ "$drops" == "$closed" ]]
# The plant's own fault, with the sim time it started and ended, in the same run directory.
echo "bus_faults_run: faults-plant.csv:"; cat "$out/run/faults-plant.csv"
grep -q '^t_s,cycle,event,target,kind,window_start_s,window_end_s,parameters$' "$out/run/faults-plant.csv"
grep -q '^2.000,20,start,magnetometer,noise_scale,2.000,4.000,scale=10$' "$out/run/faults-plant.csv"
grep -q '^4.000,40,end,magnetometer,noise_scale,2.000,4.000,scale=10$' "$out/run/faults-plant.csv"

# A SIGKILLed adcs-plantd still leaves the plant faults that happened before it died: the log is
# rewritten whenever a fault starts or ends. Both processes by hand, scaled 10x; the plant is killed
# as soon as the 2-4 s fault has ended, long before its 600 s.
mkdir -p "$out/kill"
"$bin/adcs-fsw" --bus udp:47990 --clock scaled:10 --params "$src/config/flight/jnanam.toml" >"$out/kill/fsw.log" 2>&1 &
fsw=$!
"$bin/adcs-plantd" "$src/tests/integration/data/jnanam-bus-faults.toml" --bus udp:47990 --clock scaled:10 \
  --fault-log "$out/kill/faults-plantd.csv" --duration 600 >"$out/kill/plantd.log" 2>&1 &
pid=$!
for _ in $(seq 1 100); do
  grep -q ',end,magnetometer,' "$out/kill/faults-plant.csv" 2>/dev/null && break
  sleep 0.1
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
kill -TERM "$fsw" 2>/dev/null || true
wait "$fsw" 2>/dev/null || true
echo "bus_faults_run: faults-plant.csv after SIGKILL:"; cat "$out/kill/faults-plant.csv"
grep -q '^2.000,20,start,magnetometer,noise_scale,2.000,4.000,scale=10$' "$out/kill/faults-plant.csv"
grep -q '^4.000,40,end,magnetometer,noise_scale,2.000,4.000,scale=10$' "$out/kill/faults-plant.csv"

sed 's/^probability = /probabilty = /' "$src/tests/integration/data/jnanam-bus-faults.toml" >"$out/typo.toml"
sed -i 's|"../../../config/flight/jnanam.toml"|"'"$src"'/config/flight/jnanam.toml"|' "$out/typo.toml"
set +e
msg=$("$bin/adcs-bench" run "$out/typo.toml" --bus udp --clock lockstep --out "$out/typo" --duration 1 --quiet 2>&1)
rc=$?
set -e
echo "bus_faults_run: typo -> exit $rc: $msg"
[[ "$rc" == 2 ]]
grep -q "probabilty" <<<"$msg"
[[ $(wc -l <<<"$msg") == 1 ]]
