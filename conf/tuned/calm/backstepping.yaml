# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 20 deg and at most 30 reversals per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.92 m, rudder travel 18.73 deg, 0/128 diverged. Trial 113; commit d9e82bc, 2026-12-25.
# Extra overrides: waves=calm
c1: 0.030094170872179606
tau: 6.862955482239985
w0: 0.5462319224795652
c2: 0.00318639277085766
k1: 5.3853200555706745e-09
