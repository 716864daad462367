# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 6.9 m, rudder travel 385.4 deg, 0/128 diverged. Trial 55; commit 654da2c+changes, 2026-12-24.
c1: 0.026750933291986315
tau: 2.8433393820728514
w0: 1.6574339873171726
c2: 0.0014170906789930085
k1: 0.0030700240317062797
