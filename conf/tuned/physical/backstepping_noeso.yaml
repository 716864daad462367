# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 8.04 m, rudder travel 368.5 deg, 0/128 diverged. Trial 82; commit d6d3328, 2026-12-24.
c1: 0.05742600260756569
tau: 5.165546228551995
c2: 1.3812905049908426
k1: 1.79800101823048e-07
