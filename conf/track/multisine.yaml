# The paper's "complex curve": a sum of sinusoids y = sum A_j sin(2 pi x / lambda_j + phi_j) [m].
defaults:
  - /schema/track/multisine_schema@_here_
  - _self_
amplitudes: [300.0, 100.0]
wavelengths: [5000.0, 1800.0]
phases: [0.0, 1.0]
