# Lookahead-based line-of-sight guidance (Fossen 2011, §10.3.2).
defaults:
  - /schema/guidance/los_schema@_here_
  - _self_
lookahead: 500.0   # m
