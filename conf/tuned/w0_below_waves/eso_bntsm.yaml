# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 8.09 m, rudder travel 394.7 deg, 0/128 diverged. Trial 114; commit 98a2c68+changes, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
anti_windup: true
c1: 0.15965684584761344
tau: 0.5928232640590902
w0: 0.21702325767894964
beta: 0.0004718027420658156
k: 2.578799046883682e-06
phi: 0.008172539440104919
