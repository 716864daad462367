"""The simulation core: the sampled autopilot's chain (``autopilot``), the closed loop's wiring
(``loop``), the fixed-step time loop over a batch (``integrator``), divergence and completion
(``monitor``), the metric accumulators and their catalogue (``metrics``) and the traces
(``tracing``); no Hydra.
"""
