# ITTC two-parameter spectrum, mean period T1 [s] (null: 0.772 x the PM peak period).
defaults:
  - ittc_schema
  - _self_
T1: null
