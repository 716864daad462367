# Esso Osaka, the 3.0 m model of the VLCC (Osaka University's free-running tests in the Inukai pond,
# dataset FRT-DS-ESSO; Miyauchi, Maki, Umeda, Rachman and Akimoto 2022, J Mar Sci Technol 27:1065-1083):
# main dimensions as published (Lpp 3.0 m, B 0.489 m, d 0.201 m, Cb 0.830), fresh water. For replaying
# its measured trials (python -m pipelines.trials, docs/model.md, Measured trials), at model scale.
# Design model: Nomoto K', T' identified from the four measured zig-zags of ../shared/data/esso_osaka
# (the median of the first-order fits, results/trials/identified.csv; tests/test_trials.py checks these
# numbers against the identification where the data are present), here at U = 0.4 m/s. MMG: the
# authors' set is for their cross-flow formulation and under CC BY-NC-SA (read from the data folder,
# not copied); seven hull coefficients fitted to the trials replace theirs (below). Steering gear: the model's rudder reaches its order within one 0.1 s
# sample in every trial (measured rates over 200 deg/s): an ideal servo.
defaults:
  - /schema/ship/ship_schema@_here_
  - _self_
name: esso_osaka
L: 3.0
B: 0.489
d: 0.201
Cb: 0.830
U: 0.4
K: 0.1782
T: 8.604
alpha: 0.0
T_E: 0.0
delta_max_deg: 35.0
rate_max_deg_s: 300.0
model: norrbin
windage: tanker_loaded
source: "Miyauchi et al. 2022 (FRT-DS-ESSO main dimensions); K, T identified from its measured zig-zags (python -m pipelines.trials)"
# ship.model=mmg: the authors' MMG set (Yoshimura's cross-flow hull; shipmc/plants/osaka.py maps it), read
# from the measured data folder at run time; they are the starting values of their parameter search,
# and turn 29-53 % wide with half the measured drift angle (docs/model.md, Measured trials)
mmg_data: esso_osaka/mmg
# the hull's linear and cross-flow coefficients in their place, fitted to the eight measured trials
# within the authors' search bounds (shipmc/manoeuvring/mmgfit.py; python -m pipelines.trials --fit-mmg,
# results/trials/mmg_fit.csv, row "all"; ship.mmg_fit=null: the starting set)
mmg_fit: {Y_v: -0.3403, Y_r: 0.1190, N_v: -0.07355, N_r: -0.01311, C_D: 0.6489, C_rY: 1.000, C_rN: 0.9307}
