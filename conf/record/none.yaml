# Record nothing: no recording, no quick look.
defaults:
  - /schema/record/record_schema@_here_
  - _self_
sink: none
quicklook: false
