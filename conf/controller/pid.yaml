# PID heading autopilot with conditional-integration anti-windup (the industry baseline), gains by
# pole placement on the nominal Nomoto model: Kp = T wn^2/K, Kd = (2 zeta wn T - 1)/K, Ki = wn Kp/10
# (defaults wn = 0.05 rad/s, zeta = 1).
defaults:
  - /schema/controller/pid_schema@_here_
  - _self_
  - optional /tuned@_here_: ${tuning}/pid   # the tuning's gains (conf/tuning)
