# Record nothing.
defaults:
  - record_schema
  - _self_
sink: none
