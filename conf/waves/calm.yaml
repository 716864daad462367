# Calm sea.
defaults:
  - waves_schema
  - spectrum: pm
  - _self_
Hs: 0.0
