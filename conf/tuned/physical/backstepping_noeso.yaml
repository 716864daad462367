# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.31 m, rudder travel 393.1 deg, 0/128 diverged. Trial 123; commit 742fcea, 2026-12-24.
c1: 0.042815146358531855
tau: 0.5837870086972604
c2: 0.3104806054774403
k1: 1.1824500741456972e-05
