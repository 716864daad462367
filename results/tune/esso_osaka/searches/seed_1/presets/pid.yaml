# PID tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges PID.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 10.7 m, rudder travel 265 deg, 0/128 diverged. Trial 113; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
wn: 0.009216356056979938
zeta: 1.5814138204727908
