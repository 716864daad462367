# The paper scenario (Ning et al. 2021, IEEE Access 9): YULONG at 7.2 m/s, PM waves Hs = 3 m,
# y_d = 300 sin(0.0004 pi x), ESO-BFTSM with the paper's gains, 64 Monte-Carlo replicates.
# The paper's gains only survive as a continuous-time controller, a fast servo and a start on the
# path (docs/model.md): the servo rate limit is 10 deg/s here and the run starts on the track.
defaults:
  - config_schema
  - ship: yulong
  - track: sinusoid
  - guidance: tanh
  - controller: eso_bftsm
  - waves: equivalent_rudder
  - wind: none
  - current: none
  - sensors: ideal
  - wave_filter: none
  - record: save
  - _self_
  # after _self_, so that these presets can change what this file sets
  - start: on_track
  - scenario: physical   # the sea acting through the hull, sensors, wave filter; scenario=paper: the paper
  - experiment: null   # experiment=robust_10hz: a whole run preset (conf/experiment)
  - debug: null        # debug=default: a tiny run
  - override hydra/launcher: joblib   # multiruns in parallel, one job per core (n_jobs -1)

# name of a multirun's folder under results/sweeps/ (the sweep presets set it)
sweep_name: adhoc

hydra:
  run:
    dir: results/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: results/sweeps/${sweep_name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
  callbacks:
    # shipmc/callbacks.py; the Slurm one imports the [slurm] extra only on hydra/launcher=slurm
    slurm:
      _target_: shipmc.callbacks.SlurmCallback
    aggregate:
      _target_: shipmc.callbacks.AggregateCallback
    progress:
      _target_: shipmc.callbacks.ProgressCallback
