# Lookahead-based line-of-sight guidance (Fossen 2011, §10.3.2), lookahead 500 m by default.
defaults:
  - /schema/guidance/los_schema@_here_
  - _self_
