# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4 m, rudder travel 72.84 deg, 0/128 diverged. Trial 64; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
c1: 0.00534089306931962
tau: 21.489517536234956
w0: 0.08746798643653779
c2: 0.0009269365552671939
k1: 3.5765684658110553e-10
