#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Planning time against mesh size (issue K): the seed's sphere task (configs/problems/
# sphere_reorientation.yaml: a 7 cm ball turned by pi about a horizontal axis) on geodesic
# spheres of 980 to 50,000 triangles (scripts/make_mesh.py sphere), the same contacts given as
# directions, RUNS seeds each with today's defaults through `dexplan bench`. Writes into OUT:
#   meshes/sphere_F.off, problems/sphere_F.yaml   the meshes and problems (F: frequency)
#   mesh_scaling.yaml                             the benchmark file
#   bench/                                        dexplan bench's output (runs.csv, summary.md)
#   scaling.dat                                   triangles, solved, runs, mean, median, p90 time (s)
#   scaling.svg                                   mean and median time against triangles (log-log),
#                                                 with a line of slope 1 through the first point
# Usage: scripts/mesh_scaling.sh DEXPLAN OUT [RUNS] [JOBS] [FREQUENCIES]
#   e.g. scripts/mesh_scaling.sh build/dexplan /tmp/scaling 50 1 "7 10 16 22 32 40 50"
set -euo pipefail
dexplan=$1
out=$2
runs=${3:-50}
jobs=${4:-1}
frequencies=${5:-"7 10 16 22 32 40 50"}
here=$(cd "$(dirname "$0")" && pwd)
hand=$here/../configs/hands/four_finger_hand.yaml
task=$here/../configs/problems/sphere_reorientation.yaml
mkdir -p "$out/meshes" "$out/problems"

{
  echo "name: mesh_scaling"
  echo "runs: $runs"
  echo "base_seed: 1"
  echo "time_limit: 60"
  echo "memory_limit: 4096"
  echo "problems:"
} > "$out/mesh_scaling.yaml"
names=()
for f in $frequencies; do
  python3 "$here/make_mesh.py" sphere "$out/meshes/sphere_$f.off" --radius 0.035 \
    --frequency "$f" >&2
  # The seed task (configs/problems/sphere_reorientation.yaml) with its object replaced by
  # the geodesic mesh: its poses and its contacts, given as directions from the centre,
  # which put them exactly on the mesh.
  python3 - "$task" "$out/problems/sphere_$f.yaml" "$f" "$hand" <<'PY'
import sys
task, path, f, hand = sys.argv[1:]
out, skip = [], False
for line in open(task):
    if line.startswith("#"):
        continue  # the task's header, about its own mesh
    if skip and line.startswith(" "):
        continue  # the task's object map, replaced below
    skip = False
    if line.startswith("name:"):
        line = "name: sphere_%s\n" % f
    elif line.startswith("description:"):
        line = "description: The seed's sphere task on a geodesic sphere of frequency %s.\n" % f
    elif line.startswith("hand:"):
        line = "hand: %s\n" % hand
    elif line.startswith("object:"):
        line = "object: {name: sphere_%s, shape: mesh, file: ../meshes/sphere_%s.off}\n" % (f, f)
        skip = True
    out.append(line)
open(path, "w").write("".join(out))
PY
  echo "  sphere_$f: problems/sphere_$f.yaml" >> "$out/mesh_scaling.yaml"
  names+=("sphere_$f")
done
{
  echo "experiments:"
  echo "  - problems: [$(IFS=,; echo "${names[*]}" | sed 's/,/, /g')]"
  echo "    planners: dmp"
} >> "$out/mesh_scaling.yaml"

"$dexplan" bench "$out/mesh_scaling.yaml" --out "$out/bench" --jobs "$jobs" --resume

python3 - "$out" $frequencies <<'EOF'
import csv, statistics, sys
out, freqs = sys.argv[1], sys.argv[2:]
rows = list(csv.DictReader(open(out + "/bench/runs.csv")))
with open(out + "/scaling.dat", "w") as f:
    f.write("# triangles solved runs mean_s median_s p90_s\n")
    for fr in freqs:
        times = sorted(float(r["time_s"]) for r in rows if r["problem"] == "sphere_" + fr)
        solved = sum(1 for r in rows if r["problem"] == "sphere_" + fr and r["status"] == "solved")
        if not times:
            continue
        p90 = times[min(len(times) - 1, int(0.9 * len(times)))]
        f.write("%d %d %d %.4f %.4f %.4f\n" % (20 * int(fr) ** 2, solved, len(times),
                                             statistics.mean(times), statistics.median(times), p90))
print(open(out + "/scaling.dat").read(), end="")
EOF

if command -v gnuplot > /dev/null; then
  gnuplot <<EOF
set terminal svg size 640,420 dynamic
set output "$out/scaling.svg"
set logscale xy
set xlabel "mesh triangles"
set ylabel "planning time (s)"
set key top left
set grid
first_n = real(system("awk '!/^#/ {print \$1; exit}' $out/scaling.dat"))
first_t = real(system("awk '!/^#/ {print \$4; exit}' $out/scaling.dat"))
plot "$out/scaling.dat" using 1:4 with linespoints title "mean", \
     "$out/scaling.dat" using 1:5 with linespoints title "median", \
     first_t * x / first_n with lines dashtype 2 title "linear in the triangles (from the first mean)"
EOF
  echo "wrote $out/scaling.svg" >&2
else
  echo "gnuplot not found: $out/scaling.svg skipped" >&2
fi
