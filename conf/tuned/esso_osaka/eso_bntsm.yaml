# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 11 m, rudder travel 346.7 deg, 0/128 diverged. Trial 109; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
anti_windup: true
c1: 0.003047284254791739
tau: 15.421518821289053
w0: 0.019020788083933756
beta: 0.00031772139998605695
k: 9.606979465567573e-08
phi: 0.08833445182232227
