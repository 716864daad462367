# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 11.4 m, rudder travel 101.7 deg, 0/128 diverged. Trial 66; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
c1: 0.005015677221505884
tau: 39.90478722897523
w0: 0.0351738158400631
c2: 0.0007143181781567834
k1: 6.797624195948318e-08
