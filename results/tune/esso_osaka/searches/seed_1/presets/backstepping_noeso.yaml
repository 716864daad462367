# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5.76 m, rudder travel 221.8 deg, 0/128 diverged. Trial 114; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
c1: 0.01318721805020692
tau: 21.560435438885616
c2: 0.000517466494562009
k1: 6.416759446126348e-05
