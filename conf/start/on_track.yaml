# @package sim.init
# Start on the track at its first point, on its tangent, at rest (the default; docs/model.md).
