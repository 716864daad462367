# PID tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges PID.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.29 m, rudder travel 382.7 deg, 0/128 diverged. Trial 1; commit 742fcea, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
wn: 0.12360030435237532
zeta: 1.7200096838263241
