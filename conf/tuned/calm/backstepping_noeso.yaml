# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 20 deg and at most 30 reversals per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 2.16 m, rudder travel 17.05 deg, 0/128 diverged. Trial 34; commit d9e82bc, 2026-12-25.
# Extra overrides: waves=calm
c1: 0.005626095059086941
tau: 8.66326807684803
c2: 0.05955347027280207
k1: 0.00022324695675613254
