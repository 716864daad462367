# @package sim.init
# Start 100 m to starboard of the track and 20 deg off its tangent (the robustness study's offset
# start; the paper's gains circle from it).
dy: 100.0
dpsi_deg: 20.0
