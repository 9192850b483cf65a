# Issue K's non-star-shaped meshes in the seed's four-finger hand: an L-shaped block (5,120
# triangles) turned by pi/2 about the vertical axis, and a torus ring (4,096 triangles)
# tilted by pi/2 about a horizontal axis (the problem files say how they were made). 50 runs
# each with today's defaults, 60 s per run, one job per core. Usage:
#   dexplan bench configs/benchmarks/meshes.yaml --out meshes --jobs 1
# Figures: docs/BENCHMARKS.md ("non-star-shaped meshes and mesh size").
name: meshes
runs: 50
base_seed: 1
time_limit: 60       # s per run
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  l_block: ../problems/l_block_quarter_turn.yaml
  torus_ring: ../problems/torus_ring_tilt.yaml
experiments:
  - problems: [l_block, torus_ring]
    planners: dmp
