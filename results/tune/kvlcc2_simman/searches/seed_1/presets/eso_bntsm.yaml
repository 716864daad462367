# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 3.38 m, rudder travel 73.23 deg, 0/128 diverged. Trial 121; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
anti_windup: true
c1: 0.006716493908463943
tau: 19.8378619533613
w0: 0.06954671669525353
beta: 0.00014106796924285553
k: 3.153587513142703e-07
phi: 0.0004948325523467092
