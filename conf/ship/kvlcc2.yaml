# KVLCC2 (KRISO VLCC tanker), full scale: the research-standard manoeuvring benchmark. Truth plant:
# the MMG standard model with the published hull, propeller and rudder data (Yasukawa and Yoshimura
# 2015, J Mar Sci Technol 20:37-52, Tables 1 and 4; shipmc/plants/mmg.py). Approach speed 15.5 kn; rudder
# rate 2.32 deg/s (SIMMAN 2008/2020 KVLCC2 cases). The controllers' Nomoto K, T are not published:
# they are fitted to this model's 10/10 zig-zag (shipmc/manoeuvring/manoeuvres.py, `python -m pipelines.manoeuvres`,
# results/manoeuvres/nomoto_fit.csv); T_E = 1 s is a choice (the rate limit dominates).
defaults:
  - /schema/ship/ship_schema@_here_
  - _self_
name: kvlcc2
L: 320.0
B: 58.0
d: 20.8
Cb: 0.810
U: 7.97
K: 0.0482
T: 144.7
alpha: 0.0
T_E: 1.0
delta_max_deg: 35.0
rate_max_deg_s: 2.32
model: mmg
mmg:
  nabla: 312600.0
  x_G: 11.2
  D_P: 9.86
  H_R: 15.8
  A_R: 112.5
  m_x: 0.022
  m_y: 0.223
  J_z: 0.011
  R_0: 0.022
  X_vv: -0.040
  X_vr: 0.002
  X_rr: 0.011
  X_vvvv: 0.771
  Y_v: -0.315
  Y_r: 0.083
  Y_vvv: -1.607
  Y_vvr: 0.379
  Y_vrr: -0.391
  Y_rrr: 0.008
  N_v: -0.137
  N_r: -0.049
  N_vvv: -0.030
  N_vvr: -0.294
  N_vrr: 0.055
  N_rrr: -0.013
  k0: 0.2931
  k1: -0.2753
  k2: -0.1385
  t_P: 0.220
  w_P0: 0.40
  x_P: -0.48
  C1: 2.0
  C2_plus: 1.6
  C2_minus: 1.1
  t_R: 0.387
  a_H: 0.312
  x_H: -0.464
  x_R: -0.5
  gamma_R_minus: 0.395
  gamma_R_plus: 0.640
  l_R: -0.710
  epsilon: 1.09
  kappa: 0.50
  f_alpha: 2.747
source: "Yasukawa and Yoshimura 2015 (MMG standard method), KVLCC2 full scale"
