"""The 2DCD vectoring nozzle: geometry, kinematics, actuator mechanics, aerodynamic loads.

Paper sections II-III (eq 1-23) and the coefficients C_A8e (eq 34) and C_thR (eq 36).
"""
