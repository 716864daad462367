# Calm sea.
defaults:
  - waves_schema
  - _self_
Hs: 0.0
