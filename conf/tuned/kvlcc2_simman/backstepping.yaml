# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 3.95 m, rudder travel 343.1 deg, 0/128 diverged. Trial 91; commit 4b7c81e, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
c1: 0.004920198173501384
tau: 5.6775330063716565
w0: 0.12881036128572942
c2: 0.0005117352108718256
k1: 2.069633189443502e-05
