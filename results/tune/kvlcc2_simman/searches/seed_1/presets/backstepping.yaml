# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 3.89 m, rudder travel 362.9 deg, 0/128 diverged. Trial 85; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
c1: 0.0024864399803256857
tau: 4.98912925410417
w0: 0.053770999396676344
c2: 0.016481708343920456
k1: 6.650994613489517e-08
