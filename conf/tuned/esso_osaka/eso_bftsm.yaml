# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 12.2 m, rudder travel 67.05 deg, 0/128 diverged. Trial 104; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
anti_windup: true
c1: 0.027924299779740147
tau: 82.27892529918361
w0: 0.013369246076457102
beta: 6318.0697015064225
mu: 1.3906632629192316e-08
eta: 2.500607609962253e-08
