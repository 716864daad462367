# Backstepping with dynamic surface control and the ESO (the paper's third comparison):
# delta_E = (1/b)(-c2 e2 - k1 e1 - z3 + r_d'); with the defaults c1 = 0.05, c2 = 0.2 1/s and the
# e1 weight k1 = 0.01 1/s^2 (the textbook 1 gives poles >= 1 rad/s the servo cannot follow) the
# poles of lambda^2 + (c1 + c2) lambda + c1 c2 + k1 are -0.125 +- 0.066i rad/s.
defaults:
  - /schema/controller/backstepping_schema@_here_
  - _self_
  - optional /tuned@_here_: ${tuning}/backstepping   # the tuning's gains (conf/tuning)
