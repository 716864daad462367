# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 6.28 m, rudder travel 75.43 deg, 0/128 diverged. Trial 67; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
c1: 0.018924563653840414
tau: 58.25553400090637
c2: 0.004460329222380166
k1: 1.1219418182704518e-05
