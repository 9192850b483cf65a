#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Planner soak on random objects (issue L): generates PROBLEMS random problems with
# `dexplan generate` (classes hull, extrusion, boxes, torus in turn), plans each for SEEDS
# seeds with `dexplan plan --time-limit LIMIT`, re-checks every solved plan with
# `dexplan validate`, and records per run the exit code, signal, wall time, validation and
# peak RSS (GNU time).
#
# The planner's own clock (its "time" line, planner_s) and the CPU time (cpu_s, user + system)
# are recorded too, to tell an overrun inside the planner from start-up cost or a CPU shared
# with other jobs.
#
#   scripts/soak.sh [--dexplan BIN] [--out DIR] [--problems K] [--seeds N] [--time-limit S]
#                   [--first-seed S0] [--classes "hull extrusion boxes torus"] [--slack S]
#
# Defaults: build/dexplan, soak-out, 40 problems, 3 seeds, 10 s, first seed 1.
# Problem i (from 0) has class classes[i mod #classes] and generator seed S0 + i.
# Outputs in DIR: runs.csv (one row per run), summary.md (by class), problems/ (the
# generated files), plans/; a plan that fails validation is also copied with its problem
# into DIR/invalid/. A run "hangs" if it is killed (2 x limit + 10 s) or its wall time
# exceeds limit + 5 % + 50 ms + the process start (the wall time of `dexplan inspect` on the
# same problem: start-up and loading) + S s of slack (default 0; the CTest soak_short allows
# one limit more, so it catches a planner that does not stop, not a late last sample on a
# machine shared by other jobs).
# Exit status: 0 if no run crashed (exit code 3 or a signal), hung, returned an invalid
# plan; 1 otherwise; 2 on bad usage. The last line says "soak: passed" or "soak: FAILED".
set -uo pipefail
dexplan=build/dexplan
out=soak-out
problems=40
seeds=3
limit=10
first_seed=1
classes="hull extrusion boxes torus"
slack=0
usage() { sed -n '3,/^set -uo/p' "$0" | grep '^#' | sed 's/^# \{0,1\}//'; }
while (($#)); do
  case $1 in
    --dexplan) dexplan=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --problems) problems=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --time-limit) limit=$2; shift 2 ;;
    --first-seed) first_seed=$2; shift 2 ;;
    --classes) classes=$2; shift 2 ;;
    --slack) slack=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "soak.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
for n in "$problems" "$seeds" "$first_seed"; do
  [[ $n =~ ^[0-9]+$ ]] || { echo "soak.sh: expected a non-negative integer, got '$n'" >&2; exit 2; }
done
for x in "$limit" "$slack"; do
  [[ $x =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak.sh: expected a number of seconds, got '$x'" >&2; exit 2; }
done
[[ -x $dexplan ]] || { echo "soak.sh: no executable '$dexplan'" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "soak.sh: needs GNU time (/usr/bin/time, Debian package 'time')" >&2; exit 2; }
src=$(cd "$(dirname "$0")/.." && pwd)
hand=$src/configs/hands/four_finger_hand.yaml
read -r -a class_list <<< "$classes"
rm -rf "$out/problems" "$out/plans" "$out/logs" "$out/invalid" "$out/runs.csv" "$out/summary.md"
mkdir -p "$out/problems" "$out/plans" "$out/logs"
csv=$out/runs.csv
echo "problem,class,triangles,gen_seed,plan_seed,exit,signal,status,planner_s,wall_s,cpu_s,limit_s,start_s,min_run_s,hang,validate,peak_rss_kb" > "$csv"
kill_after=$(awk -v l="$limit" 'BEGIN { printf "%d", 2 * l + 10 }')
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }

for ((i = 0; i < problems; ++i)); do
  class=${class_list[i % ${#class_list[@]}]}
  gseed=$((first_seed + i))
  name=soak_${class}_${gseed}
  yaml=$out/problems/$name.yaml
  "$dexplan" generate --class "$class" --seed "$gseed" --hand "$hand" \
    --out "$out/problems" > /dev/null 2> "$out/logs/$name.generate.txt"
  rc=$?
  if ((rc != 0)); then
    signal=
    ((rc > 128)) && signal=$((rc - 128))
    echo "$name,$class,,$gseed,,$rc,$signal,generate_failed,,,,,,,,," >> "$csv"
    echo "soak: $name: generate failed (exit $rc): $(tail -1 "$out/logs/$name.generate.txt")"
    continue
  fi
  triangles=$(awk 'NR == 2 { print $2 }' "$out/problems/$name.off")
  # The process start: start-up and loading the problem (`dexplan inspect`). A run with a
  # 1 ms limit (min_run_s) shows what the limit cannot cut short: the planner's set-up and
  # its first sample.
  t0=$(now)
  "$dexplan" inspect "$yaml" > /dev/null 2>&1
  start_s=$(elapsed "$t0" "$(now)")
  t0=$(now)
  "$dexplan" plan "$yaml" --seed 1 --time-limit 0.001 --quiet > /dev/null 2>&1
  min_run_s=$(elapsed "$t0" "$(now)")
  for ((s = 1; s <= seeds; ++s)); do
    plan=$out/plans/$name.$s.json
    log=$out/logs/$name.$s.txt
    rm -f "$plan"
    t0=$(now)
    /usr/bin/time -o "$out/logs/$name.$s.rss" -f '%M %U %S' \
      timeout --signal=KILL "$kill_after" \
      "$dexplan" plan "$yaml" --seed "$s" --time-limit "$limit" --quiet --out "$plan" \
      > "$log" 2>&1
    rc=$?
    wall=$(elapsed "$t0" "$(now)")
    read -r rss cpu_user cpu_sys < <(grep -E '^[0-9]+ ' "$out/logs/$name.$s.rss" | tail -1)
    cpu=$(awk -v u="${cpu_user:-0}" -v k="${cpu_sys:-0}" 'BEGIN { printf "%.2f", u + k }')
    signal=
    ((rc > 128)) && signal=$((rc - 128))
    status=$(awk '$1 == "status" { print $2; exit }' "$log")
    [[ -n $status ]] || status=none
    planner_s=$(awk '$1 == "time" { print $2; exit }' "$log")
    hang=$(awk -v w="$wall" -v l="$limit" -v p="$start_s" -v k="$kill_after" -v x="$slack" \
      'BEGIN { print (w > l * 1.05 + 0.05 + p + x || w >= k) ? 1 : 0 }')
    validate=
    if [[ $status == invalid_plan ]]; then
      # The planner's final ValidatePlan re-check caught an invalid plan: the net worked,
      # but the planner produced one, which the soak counts like an invalid plan returned.
      validate=CAUGHT
      mkdir -p "$out/invalid"
      cp "$yaml" "$out/problems/$name.off" "$log" "$out/invalid/"
      echo "soak: INVALID PLAN caught by the planner's final check: $name seed $s (kept in $out/invalid/)"
    elif ((rc == 0)) && [[ -f $plan ]]; then
      if "$dexplan" validate "$plan" --problem "$yaml" > "$log.validate" 2>&1; then
        validate=passed
      else
        validate=FAILED
        mkdir -p "$out/invalid"
        cp "$yaml" "$out/problems/$name.off" "$plan" "$log.validate" "$out/invalid/"
        echo "soak: INVALID PLAN: $name seed $s (kept in $out/invalid/)"
      fi
    fi
    echo "$name,$class,$triangles,$gseed,$s,$rc,$signal,$status,$planner_s,$wall,$cpu,$limit,$start_s,$min_run_s,$hang,$validate,$rss" >> "$csv"
    if [[ $rc == 3 || -n $signal || $hang == 1 ]]; then
      echo "soak: PROBLEM RUN: $name seed $s: exit $rc${signal:+ (signal $signal)}, wall $wall s, status $status"
    fi
  done
done

# Summary by class (and overall); bad = crashes + hangs + invalid plans.
python3 - "$csv" "$out/summary.md" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    groups.setdefault(r["class"], []).append(r)
groups["all"] = rows
lines = ["| class | problems | generate failed | runs | solved | solved rate | median time (s) "
         "| mean time (s) | median solved time (s) | invalid plans | crashes | hangs "
         "| peak RSS (MB) | max start (s) | max 1 ms-limit run (s) | max planner time (s) |", "|" + " --- |" * 16]
bad = 0
for c, rs in groups.items():
    runs = [r for r in rs if r["status"] != "generate_failed"]
    solved = [r for r in runs if r["exit"] == "0"]
    times = [float(r["wall_s"]) for r in runs]
    stimes = [float(r["wall_s"]) for r in solved]
    invalid = sum(r["validate"] in ("FAILED", "CAUGHT") for r in runs)
    crashes = sum(r["exit"] == "3" or r["signal"] != "" for r in rs)
    hangs = sum(r["hang"] == "1" for r in runs)
    start = max([float(r["start_s"]) for r in runs if r["start_s"]] or [0])
    minrun = max([float(r["min_run_s"]) for r in runs if r["min_run_s"]] or [0])
    ptime = max([float(r["planner_s"]) for r in runs if r["planner_s"]] or [0])
    rss = max([int(r["peak_rss_kb"]) for r in runs if r["peak_rss_kb"]] or [0]) / 1024
    if c != "all":
        bad += invalid + crashes + hangs
    f = lambda v: f"{v:.2f}" if v is not None else "-"
    lines.append(
        f"| {c} | {len(set(r['problem'] for r in rs))} "
        f"| {sum(r['status'] == 'generate_failed' for r in rs)} | {len(runs)} | {len(solved)} "
        f"| {100 * len(solved) / len(runs) if runs else 0:.0f} % "
        f"| {f(statistics.median(times) if times else None)} "
        f"| {f(statistics.mean(times) if times else None)} "
        f"| {f(statistics.median(stimes) if stimes else None)} "
        f"| {invalid} | {crashes} | {hangs} | {rss:.0f} | {start:.2f} | {minrun:.2f} | {ptime:.2f} |")
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
sys.exit(1 if bad else 0)
EOF
if (($? == 0)); then
  echo "soak: passed"
else
  echo "soak: FAILED (crashes, hangs or invalid plans: see $csv)"
  exit 1
fi
