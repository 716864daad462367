# ITTC two-parameter spectrum, mean period T1 [s] (null: 0.772 x the PM peak period).
defaults:
  - /schema/waves/spectrum/ittc_schema@_here_
  - _self_
