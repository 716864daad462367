# PID tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges PID.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 20 deg and at most 30 reversals per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.99 m, rudder travel 19.77 deg, 0/128 diverged. Trial 17; commit d9e82bc, 2026-12-25.
# Extra overrides: waves=calm
wn: 0.04662455300088419
zeta: 0.8758224746537595
