# PID tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges PID.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 3.46 m, rudder travel 73.85 deg, 0/128 diverged. Trial 119; commit 4b7c81e, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
wn: 0.016350864417030625
zeta: 1.2335833961560472
