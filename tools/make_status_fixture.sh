#!/usr/bin/env bash
# Makes tests/fixtures/realtime_status.json: the component_status table of a 4 s realtime launch
# of configs/paper.yaml as JSON rows (the fixture of tests/unit/test_run_figures.cpp).
#   tools/make_status_fixture.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's/horizon_s: 60.0/horizon_s: 4.0/' configs/paper.yaml > "$work/paper4.yaml"
"$build/bin/shipland" launch "$work/paper4.yaml" --mode realtime --out "$work/run" --no-progress --no-plot
/usr/bin/python3 - "$work/run/recording.sqlite" tests/fixtures/realtime_status.json <<'PY'
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = []
for comp, state, pub, cpu, offered, inputs, figures in db.execute(
        "SELECT component, state, publish_system_ns, cpu_time_s, offered_deadline_missed, inputs, figures "
        "FROM component_status ORDER BY publish_system_ns"):
    rows.append({"component": comp, "state": state, "publish_system_ns": pub, "cpu_time_s": cpu,
                 "offered_deadline_missed": offered, "inputs": json.loads(inputs or "[]"),
                 "figures": json.loads(figures or "{}")})
json.dump(rows, open(sys.argv[2], "w"), separators=(",", ":"))
print(f"{len(rows)} statuses into {sys.argv[2]}")
PY
