# @package _global_
# The calm-water weather setting: every controller's gains tuned alike in calm water
# (conf/tuned/calm/<controller>.yaml, written by `python -m pipelines.tune --budget 20
# --reversals-budget 30 --out results/tune/calm --presets conf/tuned/calm waves=calm`: the trials,
# seeds and rule of tuning=physical, the wear budget at most 20 deg of rudder travel and 30
# reversals per 600 s scored). An autopilot's setting for calm weather, chosen by the user as an
# officer sets the weather knob (python -m pipelines.weather compares it with the single setting
# tuning=physical; docs/compare.md, A weather setting); not the default.
