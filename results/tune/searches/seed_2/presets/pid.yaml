# PID tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges PID.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.57 m, rudder travel 361.8 deg, 0/128 diverged. Trial 15; commit 2ed78eb, 2026-12-24.
wn: 0.12093923860113874
zeta: 2.499560153023275
