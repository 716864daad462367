# A circle of 2 km radius entered heading north, turning to starboard.
defaults:
  - /schema/track/circle_schema@_here_
  - _self_
radius: 2000.0
direction: 1
laps: 1.0
