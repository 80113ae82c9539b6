#!/usr/bin/env bash
# Nothing lost under load: a realtime run of the paper's scenario (1 kHz) with two busy
# processes beside it for the whole run (this machine has two cores). Every sample a writer
# published is in the recording (what is missing are steps the writers themselves passed after
# a stall, which their OutputStatus counts); and the gaps the recorder counted itself equal
# those found by reading the database.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
realtime_variant "$paper" "$work/rt.yaml" 15.0
burners=()
for _ in 1 2; do
  ( trap 'exit 0' TERM; while :; do :; done ) &
  burners+=($!)
done
trap 'kill "${burners[@]}" 2>/dev/null || true' EXIT
status=0
"$shipland" launch "$work/rt.yaml" --out "$work/run" --no-progress --no-plot > "$work/run.log" 2>&1 &
launcher=$!
wait $launcher || status=$?
kill "${burners[@]}" 2>/dev/null || true
cat "$work/run.log"
[ "$status" -eq 0 ] || fail "launch exited $status under load"
python3 - "$work/run/recording.sqlite" "$work/run/summary.json" <<'EOF'
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
summary = json.load(open(sys.argv[2]))
counted = json.loads(db.execute("SELECT value FROM meta WHERE key = 'recorder_counts'").fetchone()[0])
topics = summary["recording"]["topics"]
problems = []
for table, t in sorted(topics.items()):
    n, last = db.execute(f"SELECT COUNT(DISTINCT seq), MAX(seq) FROM {table}").fetchone()
    missing_db = last + 1 - n
    c = counted[table]
    print(f"{table}: {n} seqs of 0-{last}; missing {missing_db} (recorder counted {c['missing']}); "
          f"published {t.get('published')}, lost {t.get('lost')}, never published {t.get('unpublished')}")
    if c["missing"] != missing_db:
        problems.append(f"{table}: the recorder counted {c['missing']} missing, the database has {missing_db}")
    if t["missing"] != missing_db:
        problems.append(f"{table}: summary.json says {t['missing']} missing, the database has {missing_db}")
    if "published" not in t:
        problems.append(f"{table}: no OutputStatus of its writer in the recording")
    elif t["lost"] != 0:
        problems.append(f"{table}: {t['lost']} published samples are not in the recording "
                        f"(recorder's gaps: {t['missing_ranges']})")
    if last != 15000:
        problems.append(f"{table}: the recording ends at seq {last}")
assert not problems, "\n".join(problems)
print("nothing lost under load")
EOF
