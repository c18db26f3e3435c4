#!/usr/bin/env bash
# A small campaign (tests/checks/slurm_campaign.yaml: two real 3 s sessions) through the Slurm
# backend on a single-node Slurm that checks/scripts/slurm-localhost starts and stops, against
# the local backend: the aggregate JSON must be the same (rows exactly; the paths differ). Then
# one result is lost and a second submit runs only that session, with the same aggregate.
#   tests/checks/slurm_localhost_test.sh ZIMP WORK_DIR
# Fails (never skips) when Slurm cannot start; slurm-localhost prints the daemons' log tails.
set -euo pipefail
zimp=$(realpath "$1")
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
# The stock controller without its solve deadline (a solve the loaded test machine delays past
# 20 ms would hold the plan in one backend's run and not the other's), beside a copy of the
# campaign that uses it.
configs=$(realpath "$here/../../datasets/configs")
sed -e "s|robot_config: |robot_config: $configs/|" -e "s|gait_config: |gait_config: $configs/|" -e "s|arm_config: |arm_config: $configs/|" \
    -e "s|solve_deadline_s: [0-9.]*|solve_deadline_s: 0|" "$configs/controller.yaml" >"$work/controller.yaml"
sed -e "s|base_scenario: ../../datasets|base_scenario: $configs/..|" -e "s|: ../../datasets/configs/|: $configs/|" \
    "$here/slurm_campaign.yaml" >"$work/campaign.yaml"
printf '    scenario.controller: %s\n' "$work/controller.yaml" >"$work/controller_line"
python3 - "$work/campaign.yaml" "$work/controller_line" <<'PY'
import sys
path, line = sys.argv[1], open(sys.argv[2]).read()
text = open(path).read().replace("    scenario.payload:", line + "    scenario.payload:", 1)
open(path, "w").write(text)
PY
campaign=$work/campaign.yaml

same_rows() {
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("rows", "sessions", "failed_sessions", "group_by", "campaign"):
    if a[k] != b[k]:
        sys.exit("aggregates differ in %s:\n%s\n%s" % (k, json.dumps(a[k]), json.dumps(b[k])))
if not a["rows"] or any(r["checked"] != r["sessions"] for r in a["rows"]):
    sys.exit("not every session was checked: %s" % json.dumps(a["rows"]))
PY
}

echo "== local backend"
"$zimp" campaign "$campaign" --jobs 2 --out "$work/local" --json >"$work/local.json"

# Runs inside the cluster (SLURM_CONF set by slurm-localhost).
export zimp campaign work
"$here/../../checks/scripts/slurm-localhost" bash -euo pipefail -c '
  echo "== slurm backend: submit"
  "$zimp" campaign "$campaign" --backend slurm --out "$work/slurm" --sbatch-arg=--time=10
  echo "== collect --wait"
  "$zimp" campaign collect "$work/slurm" --wait --poll 1 --json >"$work/slurm.json"
  sinfo
  echo "== lose one result, submit again: only that session runs"
  rm "$work/slurm/runs/regime-cd/verdict.json"
  "$zimp" campaign "$campaign" --backend slurm --out "$work/slurm" --json >"$work/resubmit.json"
  python3 -c "import json, sys; j = json.load(open(sys.argv[1])); assert j[\"array\"] == \"1\" and j[\"finished\"] == 1, j" "$work/resubmit.json"
  "$zimp" campaign collect "$work/slurm" --wait --poll 1 --json >"$work/slurm2.json"
'
same_rows "$work/local/aggregate.json" "$work/slurm/aggregate.json"
same_rows "$work/local.json" "$work/slurm2.json"
for f in aggregate.md aggregate.csv violin.png; do [ -s "$work/slurm/$f" ] || { echo "no $f" >&2; exit 1; }; done
cmp "$work/local/aggregate.csv" "$work/slurm/aggregate.csv"
echo "slurm aggregate == local aggregate"
