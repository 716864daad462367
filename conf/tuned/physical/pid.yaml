# PID tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges PID.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.63 m, rudder travel 391.9 deg, 0/128 diverged. Trial 79; commit 167b941, 2026-12-17.
wn: 0.0971837492593011
zeta: 0.6979709102397957
