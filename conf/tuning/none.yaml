# @package _global_
# Each controller's own gains (the paper's, or its config's): what scenario=paper uses.
