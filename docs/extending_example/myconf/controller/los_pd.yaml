# A user controller: _target_ names a class importable from PYTHONPATH.
_target_: mylab.LosPd
Kp: 1.0
Kd: 60.0
