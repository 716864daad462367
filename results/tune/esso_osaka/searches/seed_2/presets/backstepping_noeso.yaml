# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5.37 m, rudder travel 271.5 deg, 0/128 diverged. Trial 97; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
c1: 0.00855801318504461
tau: 19.402768022658428
c2: 0.00693217308034562
k1: 4.0590539253649556e-05
