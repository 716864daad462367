# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 2.95 m, rudder travel 334.2 deg, 0/128 diverged. Trial 82; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
c1: 0.009801287091638711
tau: 6.0751213849051675
c2: 0.040548709084573226
k1: 1.1534911716958596e-08
