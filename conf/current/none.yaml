# No current.
defaults:
  - /schema/current/current_schema@_here_
  - _self_
