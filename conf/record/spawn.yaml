# Open a Rerun viewer and stream replicate 0 into it.
defaults:
  - record_schema
  - _self_
sink: spawn
