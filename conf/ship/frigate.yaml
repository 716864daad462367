# Frigate (ROV Zefakkel, Van Amerongen 1982) from Fossen's MSS frigate.m: Norrbin model
# T r' + n3 r^3 + r = K delta with K, T, n3 tabulated against U (6-12 m/s), linear interpolation;
# servo delta' = delta_c - delta (T_E = 1 s), 30 deg, 10 deg/s. Length 100 m; B, d and Cb are not
# published with it and are typical frigate values, used only by the physical wave models.
defaults:
  - /schema/ship/ship_schema@_here_
  - _self_
name: frigate
L: 100.0
B: 12.0
d: 4.0
Cb: 0.5
U: 9.0
K: 0.18
T: 27.0
speed: 9.0
table_U: [6.0, 9.0, 12.0]
table_K: [0.08, 0.18, 0.23]
table_T: [20.0, 27.0, 21.0]
table_n3: [0.4, 0.6, 0.3]
T_E: 1.0
delta_max_deg: 30.0
rate_max_deg_s: 10.0
# truth plant: the design model itself; ship.model=clarke: the linear 3-DOF model of L, B, d, Cb
# (docs/model.md, Truth plants; results/manoeuvres/ compares the two)
model: norrbin
source: "Fossen, MSS frigate.m (Van Amerongen 1982)"
