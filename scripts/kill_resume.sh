#!/usr/bin/env bash
# Kill-and-resume, the long run (docs/reliability.md#kill-and-resume): runs a
# command once uninterrupted, then KILLS times more, each SIGKILLed at a
# seeded random moment of its run (10 % to 90 % of the uninterrupted run's
# wall time), then resumed (--resume, when a checkpoint was written) or rerun,
# and compares every output with the uninterrupted run's, and that no *.tmp-*
# file is left. What may differ is left out: timings.json, log.txt,
# checkpoint/, config.toml, video.mp4 (a resumed video covers the resumed
# part), report.json's video/outputs entries, every JSON file's provenance,
# seconds, started_at and times, the run folder's own path in JSON files,
# brush_model.json's calibration.run and sweep.csv's seconds column.
#   scripts/kill_resume.sh [KILLS] [SEED] -- sfrida-args-without---out
# e.g. scripts/kill_resume.sh 10 14 -- execute --plan runs/sunset/plan.json --checkpoint-every 1
#      scripts/kill_resume.sh 10 14 -- sweep --grid assets/calibration/sweep_2x2.json --jobs 2
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sfrida="${SFRIDA:-$root/build/apps/sfrida}"
kills="${1:-10}"; seed="${2:-14}"
shift 2 || true
[ "${1:-}" = "--" ] && shift
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
start=$(date +%s.%N)
"$sfrida" "$@" --out "$work/ref" --quiet >/dev/null
wall=$(echo "$(date +%s.%N) - $start" | bc)
same() {  # same REF DIR: every output that must be byte-identical
  /usr/bin/python3 - "$1" "$2" <<'PY'
import csv, io, json, os, sys
ref, out = sys.argv[1:3]
skip_names = {"timings.json", "log.txt", "config.toml", "video.mp4"}
def files(root):
    found = set()
    for d, _, names in os.walk(root):
        rel = os.path.relpath(d, root)
        if rel.split(os.sep)[0] == "checkpoint":
            continue
        for n in names:
            if n not in skip_names:
                found.add(os.path.normpath(os.path.join(rel, n)))
    return found
def strip(j, keys):
    if isinstance(j, dict):
        return {k: strip(v, keys) for k, v in j.items() if k not in keys}
    if isinstance(j, list):
        return [strip(v, keys) for v in j]
    return j
def content(path):
    name = os.path.basename(path)
    data = open(path, "rb").read()
    if name.endswith(".json"):
        # Times and each run's own command line (provenance) differ run to run.
        # A sweep's done.json carries its job's times; its job table names
        # the sweep folder, which is each run's own.
        text = data.decode().replace(os.path.abspath(root_of[path]), "DIR")
        j = strip(json.loads(text), {"provenance", "seconds", "started_at", "times"})
        if name == "report.json":
            j.pop("video", None)
            j.pop("outputs", None)
        if name == "brush_model.json":
            j.get("calibration", {}).pop("run", None)
        return j
    if name == "sweep.csv":
        rows = list(csv.reader(io.StringIO(data.decode())))
        if rows and "seconds" in rows[0]:
            c = rows[0].index("seconds")
            for r in rows[1:]:
                r[c] = ""
        return rows
    return data
root_of = {}
a, b = files(ref), files(out)
for f in a: root_of[os.path.join(ref, f)] = ref
for f in b: root_of[os.path.join(out, f)] = out
bad = sorted(a ^ b) + sorted(f for f in a & b if content(os.path.join(ref, f)) != content(os.path.join(out, f)))
tmp = [f for f in b if ".tmp-" in f]
if bad or tmp:
    print("differs: " + ", ".join(bad + ["temporary " + t for t in tmp]))
    sys.exit(1)
PY
}
RANDOM=$seed
survived=0; tried=0
for k in $(seq 1 "$kills"); do
  out="$work/kill$k"
  # 10..89 % of the run, in shell arithmetic (bc's % with a scale is not a remainder)
  percent=$((10 + RANDOM % 80))
  at=$(echo "scale=3; $wall * $percent / 100" | bc)
  "$sfrida" "$@" --out "$out" --quiet >/dev/null 2>&1 & pid=$!
  sleep "$at"
  # A child that has ended is a zombie until waited for: kill would still succeed.
  state=$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null || echo gone)
  kill -KILL $pid 2>/dev/null || true; wait $pid 2>/dev/null || true
  if [ "$state" = Z ] || [ "$state" = gone ]; then
    echo "kill $k at ${at} s: the run had ended before the kill, not counted"; continue
  fi
  how=rerun
  if [ -f "$out/checkpoint/state.bin" ]; then how=resume; "$sfrida" "$@" --out "$out" --quiet --resume "$out" >/dev/null
  else "$sfrida" "$@" --out "$out" --quiet >/dev/null; fi
  tried=$((tried + 1))
  if same "$work/ref" "$out"; then survived=$((survived + 1)); echo "kill $k at ${at} s: $how, identical"
  else echo "kill $k at ${at} s: $how, DIFFERS"; fi
done
echo "kill_resume: $survived of $tried kills survived (uninterrupted run ${wall} s)"
# No kill landed: nothing was tested.
[ "$tried" -gt 0 ] && [ "$survived" -eq "$tried" ]
