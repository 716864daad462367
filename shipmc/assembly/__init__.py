"""From a config to a batch of replicates: the structured schemas (``config``), the domain objects
built from a composed config with each replicate's random streams (``build``), every input
check (``validation``), the batches run in chunks and worker processes (``montecarlo``) and the
progress lines (``progress``).
"""
