# @package _global_
# Gains tuned alike with every ESO's bandwidth w0 searched only up to a third of the sea's peak
# encounter frequency on the initial course, the limit above which the job warns that the ESO takes
# the waves for a disturbance (conf/tuned/w0_below_waves/<controller>.yaml, written by
# `python -m pipelines.tune --w0-below-waves --out results/tune/w0_below_waves --presets
# conf/tuned/w0_below_waves`; PID and backstepping without an ESO come out as in tuning=physical).
# An alternative for comparison (docs/compare.md), not the default.
