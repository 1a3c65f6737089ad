#!/usr/bin/env bash
# A real single-node Slurm cluster (Debian's munged, slurmctld, slurmd; scripts/slurm-local-cluster.sh)
# started by this test on this machine, and the same lock-step campaign through both executors
# (issue 16): the per-run metrics, seeds and dispersions of campaign.json must be identical whichever
# executor ran the runs. Then: --no-wait + `campaign collect` gathers the same numbers, and a failing
# task is reported with its seed, its log and a --run-seed rerun line. The cluster is stopped at the end,
# also on failure (trap). A machine where the daemons cannot start FAILS this test with the reason.
#
#   slurm_campaign.sh BIN_DIR SOURCE_DIR [RUNS] [DURATION_S] [SCENARIO]
# Default scenario: jnanam-nominal with its pointing window moved from the second orbit to t = 200 s, so
# that a short run still has APE/AKE to compare (by hand: the real jnanam-nominal, docs/bench.md).
set -euo pipefail
bin=${1:?BIN_DIR}; src=${2:?SOURCE_DIR}
runs=${3:-6}; duration=${4:-500}; scenario=${5:-}
py=/usr/bin/python3

work=$(mktemp -d /tmp/adcs-slurm-test.XXXXXX)
cluster=$work/cluster
cleanup() {
  "$src/scripts/slurm-local-cluster.sh" stop "$cluster" || true
  if [[ ${KEEP_WORK:-0} == 1 ]]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
if [[ -z $scenario ]]; then
  scenario=$work/jnanam-nominal-short.toml
  sed -e 's|^metrics_start_s = .*|metrics_start_s = 200.0|' \
      -e "s|^parameters_file = \"\.\./flight/|parameters_file = \"$src/config/flight/|" \
      "$src/config/scenarios/jnanam-nominal.toml" >"$scenario"
  grep -q "^metrics_start_s = 200.0" "$scenario" && grep -q "parameters_file = \"$src/config/flight/" "$scenario" ||
    { echo "FAIL: cannot derive the short scenario from jnanam-nominal.toml" >&2; exit 1; }
  ! grep -q '^\[bus\]' "$scenario" || { echo "FAIL: jnanam-nominal.toml has a [bus] table now: merge the one below" >&2; exit 1; }
  # Lock-step's wall-clock watchdogs (adcs-fsw's 0.5 s sensor deadline, the plant's 2 s echo timeout) are
  # there to catch a dead process; on a CI machine whose cores other jobs hold they fire on a merely
  # starved one and change a run's numbers (docs/bench.md "On a cluster"): relaxed here, as for campaigns
  # on shared nodes.
  printf '\n[bus]\nlockstep_timeout_s = 60.0\nlockstep_sensor_deadline_s = 20.0\nlockstep_sync_loss_s = 120.0\n' >>"$scenario"
fi
fail() { echo "FAIL: $*" >&2; exit 1; }

# slurmctld / slurmd TCP ports from our pid, so two runs of this test never share a controller.
port=$((30000 + ($$ % 15000) * 2))
if ! out=$("$src/scripts/slurm-local-cluster.sh" start "$cluster" "$port" 2>&1); then
  echo "$out" >&2
  fail "the single-node Slurm cluster did not start (packages: munge slurmctld slurmd slurm-client; see above)"
fi
eval "$out"   # export SLURM_CONF=...
sinfo >&2

common=(campaign "$scenario" --runs "$runs" --duration "$duration" --seed 16 --jobs 2 --keep none --bench "$bin/adcs-bench")
t0=$(date +%s.%N)
"$bin/adcs-bench" "${common[@]}" --executor local --out "$work/local" >"$work/local.txt" 2>&1 ||
  { rc=$?; cat "$work/local.txt"; fail "local campaign exit $rc"; }
t1=$(date +%s.%N)
"$bin/adcs-bench" "${common[@]}" --executor slurm --poll 0.5 --time-limit 10 --out "$work/slurm" >"$work/slurm.txt" 2>&1 ||
  { rc=$?; cat "$work/slurm.txt"; fail "slurm campaign exit $rc"; }
t2=$(date +%s.%N)
grep -q "Slurm job" "$work/slurm.txt" || { cat "$work/slurm.txt"; fail "no Slurm progress line"; }

# Same numbers everywhere: seeds, dispersions and every metric of every run, bit for bit.
compare() {
  $py - "$1" "$2" <<'EOF'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["executor"] != b["executor"] or sys.argv[1] != sys.argv[2]
ra, rb = a["results"], b["results"]
assert len(ra) == len(rb) > 0, (len(ra), len(rb))
def misses(run):
    try:
        return json.load(open(run["run_dir"] + "/fsw.json")).get("deadline_misses")
    except OSError:
        return "no fsw.json"
for x, y in zip(ra, rb):
    for key in ("index", "seed", "ok", "metrics", "dispersions"):
        assert x[key] == y[key], (f"run {x['index']}: {key} differs: {x[key]} vs {y[key]} "
                                  f"(adcs-fsw deadline_misses {misses(x)} vs {misses(y)}; {x['reason']} / {y['reason']})")
    assert x["ok"], f"run {x['index']} failed: {x['reason']}"
    present = [k for k, v in x["metrics"].items() if v is not None]
    assert len(present) >= 3, f"run {x['index']}: too few metrics to compare: {x['metrics']}"
assert a["summary"] == b["summary"]
print(f"{len(ra)} runs identical: " + ", ".join(f"{k}={v}" for k, v in ra[0]["metrics"].items()))
EOF
}
compare "$work/local/campaign.json" "$work/slurm/campaign.json" || fail "local and Slurm campaigns differ"
# campaign.csv: equal but for column 4 (the wall time of each run) and the campaign folder in the paths.
cmp <(cut -d, -f1-3,5- "$work/local/campaign.csv" | sed "s|$work/local/|DIR/|g") \
    <(cut -d, -f1-3,5- "$work/slurm/campaign.csv" | sed "s|$work/slurm/|DIR/|g") || fail "campaign.csv differs"

# --no-wait, then collect: the same campaign gathered by a second process.
"$bin/adcs-bench" campaign "$scenario" --runs 2 --duration "$duration" --seed 16 --keep none --bench "$bin/adcs-bench" \
  --executor slurm --no-wait --out "$work/detached" >"$work/detached.txt" 2>&1 || { cat "$work/detached.txt"; fail "--no-wait submission"; }
grep -q "campaign collect" "$work/detached.txt" || fail "--no-wait did not print the collect command"
"$bin/adcs-bench" campaign collect "$work/detached" >"$work/collect.txt" 2>&1 || { rc=$?; cat "$work/collect.txt"; fail "collect exit $rc"; }
$py - "$work/local/campaign.json" "$work/detached/campaign.json" <<'EOF' || fail "collected runs differ from the local ones"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for x, y in zip(a["results"][:2], b["results"]):
    assert (x["seed"], x["metrics"]) == (y["seed"], y["metrics"]), (x, y)
assert len(b["results"]) == 2 and b["executor"] == "slurm"
EOF

# A failing task (its adcs-fsw does not exist): reported with its seed, its log and a --run-seed rerun.
set +e
"$bin/adcs-bench" campaign "$scenario" --runs 1 --duration 20 --seed 16 --bench "$bin/adcs-bench" --fsw /nonexistent/adcs-fsw \
  --executor slurm --poll 0.5 --out "$work/failing" >"$work/failing.txt" 2>&1
rc=$?
set -e
[[ $rc == 1 ]] || { cat "$work/failing.txt"; fail "a failing Slurm task: exit $rc, expected 1"; }
seed=$($py -c 'import json,sys; print(json.load(open(sys.argv[1]))["results"][0]["seed"])' "$work/failing/campaign.json")
grep -q "run 000 seed $seed" "$work/failing.txt" || { cat "$work/failing.txt"; fail "the failure does not name its seed"; }
grep -q "log: .*harness.log" "$work/failing.txt" || { cat "$work/failing.txt"; fail "the failure does not name its log"; }
grep -q "rerun: adcs-bench campaign .* --run-seed $seed .*--executor slurm" "$work/failing.txt" ||
  { cat "$work/failing.txt"; fail "no --run-seed rerun line"; }
grep -q "Slurm job" "$work/failing/campaign.json" || fail "campaign.json does not name the Slurm job of the failure"

$py - "$runs" "$t0" "$t1" "$t2" "$duration" <<'EOF'
import sys
r, t0, t1, t2 = int(sys.argv[1]), *map(float, sys.argv[2:5])
print(f"throughput: local {r / (t1 - t0) * 3600:.0f} runs/h ({t1 - t0:.1f} s), slurm {r / (t2 - t1) * 3600:.0f} runs/h "
      f"({t2 - t1:.1f} s); {r} runs of {sys.argv[5]} s sim time, 2 at a time")
EOF
echo "PASS: local and single-node Slurm campaigns identical"
