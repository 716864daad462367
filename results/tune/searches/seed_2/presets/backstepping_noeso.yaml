# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.43 m, rudder travel 385.5 deg, 0/128 diverged. Trial 109; commit 2ed78eb, 2026-12-24.
c1: 0.09547570773055056
tau: 0.7076619095975542
c2: 0.023224659849828782
k1: 0.0033567301308098673
