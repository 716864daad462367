# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 11.8 m, rudder travel 130.4 deg, 0/128 diverged. Trial 119; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
c1: 0.01992758384235877
tau: 40.87295313908838
w0: 0.027656302122273307
c2: 0.0009811066762312323
k1: 5.372265068993204e-10
