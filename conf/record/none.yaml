# Record nothing.
defaults:
  - /schema/record/record_schema@_here_
  - _self_
sink: none
