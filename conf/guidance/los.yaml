# Lookahead-based line-of-sight guidance (Fossen 2011, §10.3.2).
defaults:
  - los_schema
  - _self_
lookahead: 500.0   # m
