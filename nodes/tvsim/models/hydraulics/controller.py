"""Position controller: PID with a filtered derivative and conditional-integration anti-windup.

i = i_ff + Kp e + Ki I + Kd D, saturated at +-rated current; I integrates e only while |e| is inside
the integration band and the output is not pushing further into saturation; D is the first-
order filtered derivative of the measured position (no derivative kick on command steps).
i_ff is an optional feed-forward current (the command-rate feed-forward of the bank).
"""

from __future__ import annotations

from numba import njit

__all__ = ["pid"]


@njit(cache=True, error_model="numpy")
def pid(cmd, meas, integ, dfilt, dt, kp, ki, kd, wd, band, i_max, i_ff=0.0):
    """(current [A], new integrator, new derivative-filter state, saturated).

    Parameters
    ----------
    cmd : float
        Position command [m].
    meas : float
        Measured position [m].
    integ : float
        Integrator [m s].
    dfilt : float
        Derivative-filter state [m].
    dt : float
        Time step [s].
    kp : float
        Proportional gain [A/m].
    ki : float
        Integral gain [A/(m s)].
    kd : float
        Derivative gain [A s/m].
    wd : float
        Derivative filter bandwidth [rad/s].
    band : float
        Integrate only while the error is below this [m].
    i_max : float
        Current limit [A].
    i_ff : float, optional
        Feed-forward current [A].

    Returns
    -------
    tuple
        (current [A], integrator, derivative-filter state, saturated).
    """
    e = cmd - meas
    # filtered derivative of -meas: dfilt tracks meas through a first-order lag
    d = -wd * (meas - dfilt)
    dfilt_new = dfilt + dt * wd * (meas - dfilt)
    u = i_ff + kp * e + ki * integ + kd * d
    sat = False
    if u > i_max:
        u, sat = i_max, True
    elif u < -i_max:
        u, sat = -i_max, True
    if abs(e) < band and not (sat and u * e > 0.0):
        integ = integ + e * dt
    return u, integ, dfilt_new, sat
