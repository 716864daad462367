# @package _global_
# The physical sea (docs/model.md, Two seas; Sensors; Wave filters): wave loads from the hull, encounter that
# follows the ship, sensors that see the wave motion and noise, a Kalman wave filter, and the
# robust ESO-BFTSM as a 10 Hz autopilot on the ship's own 3 deg/s steering gear.
defaults:
  - override /waves: physical
  - override /sensors: marine
  - override /wave_filter: kalman
  - override /controller: eso_bftsm_robust
sim:
  mode: sampled
  Ts: 0.1
  dt: 0.1
ship:
  rate_max_deg_s: 3.0
