# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 2.83 m, rudder travel 263.3 deg, 0/128 diverged. Trial 86; commit 4b7c81e, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
c1: 0.012095047862460517
tau: 7.311350919530923
c2: 0.029281379092754536
k1: 1.8169202758002146e-09
