# @package _global_
# Start 100 m to starboard of the track and 20 deg off its tangent (the robustness study's offset
# start; the paper's gains circle from it); the start-up response is what this cell measures, so
# it is scored from t = 0.
sim:
  init:
    dy: 100.0
    dpsi_deg: 20.0
metrics:
  run_in: 0.0
