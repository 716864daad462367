# A circle of 2 km radius entered heading north, turning to starboard, one lap (the defaults).
defaults:
  - /schema/track/circle_schema@_here_
  - _self_
