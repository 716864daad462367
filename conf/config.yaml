# What runs by default (docs/model.md, Two seas): YULONG at 7.2 m/s on the paper's track
# y_d = 300 sin(0.0004 pi x) in a Pierson-Moskowitz sea of Hs = 3 m acting through the hull (wave
# loads from the Froude-scaled S175 data, an encounter that follows the ship, drift with sway
# inertia), marine sensors (a FOG-class compass, GNSS with its ground velocity) with a position
# filter, Fossen's band-pass Kalman wave filter, a 0.25 deg gear band, and the
# paper's ESO-BFTSM with the gains pipelines.tune gave it on this sea (every controller tuned
# alike, docs/compare.md) as a 10 Hz autopilot on a 3 deg/s steering gear; 64 Monte-Carlo
# replicates of 750 s, scored after a 150 s run-in (metrics.run_in, shipmc/simulation/metrics.py).
# scenario=paper (conf/scenario/paper.yaml) is the paper's idealisation instead.
defaults:
  - config_schema
  - ship: yulong
  - track: sinusoid
  - guidance: tanh
  - controller: eso_bftsm
  - waves: physical
  - wind: none
  - current: none
  - sensors: marine
  - wave_filter: kalman
  # after wave_filter: tuning=notch sets the filter its gains were tuned with
  - tuning: physical   # tuning=none: the controller's own gains (conf/tuning, conf/tuned)
  - record: save
  - _self_
  # after _self_, so that these presets can change what this file sets
  - start: on_track
  - scenario: null     # scenario=paper: the paper's idealisation
  - experiment: null   # experiment=robust_10hz: a whole run preset (conf/experiment)
  - debug: null        # debug=default: a tiny run
  - override hydra/launcher: local    # multiruns in parallel, one job per core (shipmc/running/launching.py)

sim:   # a 10 Hz digital autopilot (zero-order hold; the schema's sim.mode=sampled), its sample time the step
  Ts: 0.1
  dt: 0.1
  duration: 750.0   # 600 s scored after the run-in (metrics.run_in: null, min(150 s, duration / 4))
ship:
  rate_max_deg_s: 3.0   # every ship's gear at YULONG's 3 deg/s (the ship configs' own rates: ship.rate_max_deg_s=...)
# the autopilot's nonlinearities, for every controller [choice, docs/model.md, Autopilot]: a gear
# band of 0.25 deg on the rudder order, as backlash (the order stops at the band's edge, as a
# follow-up gear with proportional valves stops within its deadband of the order; about 0.2-0.3 deg
# on a modern electro-hydraulic gear, against the 1 deg of IMO MSC.64(67) Annex 3's minimum); no
# yaw (weather) deadband: that is a course-keeping feature, and a track-control autopilot, which
# every run here is, does not ignore a heading error (autopilot.yaw_deadband_deg=0.5 for a study
# of it); scenario=paper has neither
autopilot:
  yaw_deadband_deg: 0.0
  rudder_deadband_deg: 0.25   # as backlash (the schema's rudder_deadband_kind)

# name of a multirun's folder under results/sweeps/ (the sweep presets set it)
sweep_name: adhoc

hydra:
  run:
    dir: results/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: results/sweeps/${sweep_name}/${now:%Y-%m-%d_%H-%M-%S}
    # a job's folder says its settings: 3_controller=backstepping_noeso (shipmc.assembly.config.job_dir_name)
    subdir: ${shipmc_job_dir:${hydra.job.num},${hydra.job.override_dirname}}
  job:
    chdir: false
  callbacks:
    # shipmc/running/callbacks.py; the Slurm one imports the [slurm] extra only on hydra/launcher=slurm
    slurm:
      _target_: shipmc.running.callbacks.SlurmCallback
    local:
      _target_: shipmc.running.callbacks.LocalCallback
    aggregate:
      _target_: shipmc.running.callbacks.AggregateCallback
    progress:
      _target_: shipmc.running.callbacks.ProgressCallback
