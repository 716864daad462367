# ESO-BFTSM with the paper's gains (§IV); corrected law, see shipmc/controllers.py.
defaults:
  - /schema/controller/eso_bftsm_schema@_here_
  - _self_
c1: 1.0
tau: 3.0
gamma: 1.4
lam: 1.2857142857142858   # 9/7
alpha: 1.0
beta: 125.0
m_over_n: 0.9636363636363636   # 53/55
mu: 1.0
eta: 0.01
w0: 100.0
