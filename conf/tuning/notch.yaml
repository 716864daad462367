# @package _global_
# PID's gains tuned with the notch wave filter on the default sea, and that filter
# (conf/tuned/notch/pid.yaml, written by `python -m pipelines.tune --controllers pid --out
# results/tune/notch --presets conf/tuned/notch wave_filter=notch`: the same trials, replicates,
# budget and rule as tuning=physical). Only PID has such a preset: another controller keeps its own gains.
defaults:
  - override /wave_filter: notch
