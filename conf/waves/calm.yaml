# Calm sea.
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - _self_
Hs: 0.0
