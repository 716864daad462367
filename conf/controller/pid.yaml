# PID heading autopilot with conditional-integration anti-windup (the industry baseline), gains by
# pole placement on the nominal Nomoto model: Kp = T wn^2/K, Kd = (2 zeta wn T - 1)/K, Ki = wn Kp/10.
defaults:
  - /schema/controller/pid_schema@_here_
  - _self_
wn: 0.05
zeta: 1.0
