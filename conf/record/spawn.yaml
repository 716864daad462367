# Open a Rerun viewer and stream replicate 0 into it.
defaults:
  - /schema/record/record_schema@_here_
  - _self_
sink: spawn
