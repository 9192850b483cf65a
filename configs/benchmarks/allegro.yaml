# The Allegro-like hand (configs/hands/allegro_like.yaml, issue H) on five tasks: a 7 cm ball
# turned by pi about a horizontal and about the vertical axis, a 6 cm cube turned by pi/2
# about a horizontal axis, a 6.5 cm cube by pi/2 about the vertical axis (6 cm is impossible
# for this hand under the method's model: configs/problems/allegro_cube_vertical.yaml says
# why) and a 5 x 8 cm can rolled by pi/2 about its axis. 50 runs each with the seed's
# planner: with the defaults, with the free-pose projection and with the seed's sampler, 60 s
# per run. Usage:
#   dexplan bench configs/benchmarks/allegro.yaml --out allegro --jobs 1
#   dexplan bench configs/benchmarks/allegro.yaml --out allegro --jobs 1 --only '*.dmp'
# Figures: docs/BENCHMARKS.md (the first section, "Current figures", for today's defaults and
# the cube about z; "the default node sampler" for the seed's sampler).
# A first look with the seed's sampler (`dexplan plan`, seeds 1-5, 60 s, dexplan at 4665128,
# on a 2-core machine busy compiling): the can 5/5 (0.2-0.9 s, 4 regrasps, every plan valid), the other four
# tasks 0/5: their graphs never grew past the start, the goal and (ball about x) two more
# nodes in 400-1500 samples per run, most of which never reached the force-closure test
# (ball about z, seed 1: 815 samples, 12 force-closure tests, 2 collision checks).
name: allegro
runs: 50
base_seed: 1
time_limit: 60       # s per run
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  ball_horizontal: ../problems/allegro_ball_horizontal.yaml
  ball_vertical: ../problems/allegro_ball_vertical.yaml
  cube_horizontal: ../problems/allegro_cube_horizontal.yaml
  cube_vertical: ../problems/allegro_cube_vertical.yaml
  can_roll: ../problems/allegro_can_roll.yaml
# The seed's contact sampler draws contacts facing each finger's base, sides this hand's
# fingers (in a row, curling back over the palm) mostly cannot touch; `reachable` draws them
# where each finger reaches (docs/planning.md). Both are run.
# The defaults (contact_sampling: reachable, node_projection: fixed_pose) keep each sample's
# object pose and project each finger alone, drawing again the fingers that fail
# (docs/planning.md): the acceptance runs of issue H. The other two sets are the seed's
# free-pose projection with reachable contacts, and the seed's sampler.
parameter_sets:
  reachable_free_pose: {node_projection: free_pose}
  seed_sampler: {contact_sampling: facing_bases, node_projection: free_pose}
experiments:
  - problems: [ball_horizontal, ball_vertical, cube_horizontal, cube_vertical, can_roll]
    planners: dmp
    parameters: [default, reachable_free_pose, seed_sampler]
