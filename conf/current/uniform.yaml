# A uniform 0.5 m/s (1 kn) current setting east, as kinematic drift of the ground track.
defaults:
  - /schema/current/current_schema@_here_
  - _self_
speed: 0.5
