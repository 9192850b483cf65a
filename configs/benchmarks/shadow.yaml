# The Shadow-like hand (configs/hands/shadow_like.yaml, issue H) turning a 7 cm ball by pi
# about a horizontal axis (configs/problems/shadow_ball_horizontal.yaml): 50 runs with the
# seed's planner: with the defaults, with the free-pose projection and with the seed's
# sampler, 60 s per run. Usage:
#   dexplan bench configs/benchmarks/shadow.yaml --out shadow --jobs 1
# (150 runs of at most 60 s: up to 150 min with one job; `--only shadow_ball.dmp` for the
# defaults alone). Figures: docs/BENCHMARKS.md (the first section).
# A first look (`dexplan plan`, seeds 1-5, 60 s, on a 2-core machine busy compiling):
# 0/5 with the default sampler (dexplan at 3dcb0aa: graphs of 2-10 nodes and 0-5 edges in
# 790-1080 samples, most samples failing before the force-closure test) and 0/5 with
# `reachable` (a build of ced79cc: 2-12 nodes, 0-8 edges in 1150-1510 samples; of the
# samples that were force closure, most then failed the collision check, in our own
# emulation mostly between neighbouring fingers, 22 mm apart with 20 mm fingertips).
# The same start and goal grasp with the ball turned by pi/4 instead: 5/5 with the default
# sampler in 0.2-0.7 s, 4 regrasps, every plan valid; by pi/3 (default sampler) or pi/2
# (both samplers), seed 1: no plan in 60 s.
name: shadow
runs: 50
base_seed: 1
time_limit: 60       # s per run
kill_grace: 10       # s more before a run that does not return is killed
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  shadow_ball: ../problems/shadow_ball_horizontal.yaml
# The seed's contact sampler draws contacts facing each finger's base; this hand's first and
# little fingers' bases lie almost sideways of the ball, which they reach only from the
# knuckles' side. `reachable` draws contacts where each finger reaches (docs/planning.md).
parameter_sets:
  reachable_free_pose: {node_projection: free_pose}
  seed_sampler: {contact_sampling: facing_bases, node_projection: free_pose}
experiments:
  - problems: shadow_ball
    planners: dmp
    parameters: [default, reachable_free_pose, seed_sampler]
