# @package _global_
# A tiny, fast run for trying things: 2 replicates of 20 s in one process, nothing recorded.
#   shipmc debug=default [overrides]
defaults:
  - override /record: none
mc:
  runs: 2
  workers: 1
sim:
  duration: 20.0
