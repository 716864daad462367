# S175 container ship (ITTC's standard hull; Lpp 175 m): manoeuvring from Son and Nomoto's linear
# model in Fossen's MSS (Lcontainer.m, at 7 m/s, the model's default speed), reduced to first-order
# Nomoto without roll: K' = 2.731, T' = T1 + T2 - T3 = 3.972 (docs/model.md, Ships; the reduction is
# recomputed from the matrices in tests/test_hydro.py); no cubic term in a linear model (alpha = 0).
# Steering gear: 35 deg (SOLAS II-1/29's hard-over angle; MSS's container.m limits its simulation
# to 10 deg, with which no controller here holds the track at Hs 3 m: the mean yaw drift alone
# takes half of it), 5 deg/s and a 1 s lag as container.m (conf/config.yaml sets every ship's gear
# to 3 deg/s). Hull and its own hydrodynamic data: MSS's ShipX file (shipmc/data/mss/s175.mat, MIT
# licence). The controllers' tuned gains are YULONG's: on the default sea the tuned ESO-BFTSM tracks
# this ship at 8.2 m cross-track RMS (8 replicates, 0 diverged; with 10 deg: 3 of 8 diverged).
defaults:
  - /schema/ship/ship_schema@_here_
  - _self_
name: s175
L: 175.0
B: 25.4
d: 9.5
Cb: 0.569
U: 7.0
K: 0.10923
T: 99.311
alpha: 0.0
T_E: 1.0
delta_max_deg: 35.0
rate_max_deg_s: 5.0
model: norrbin
hydro: s175
source: "Son and Nomoto 1982 via Fossen, MSS Lcontainer.m; ShipX data MSS HYDRO s175.mat"
