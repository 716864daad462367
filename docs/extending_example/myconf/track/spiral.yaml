_target_: mylab.Spiral
r0: 3000.0
a: 150.0
turns: 0.5
