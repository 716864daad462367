# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 2.73 m, rudder travel 186.2 deg, 0/128 diverged. Trial 98; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
c1: 0.005743285007853235
tau: 8.678082237589994
c2: 0.01154762677502819
k1: 0.00024539342689734565
