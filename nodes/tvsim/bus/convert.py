"""Wire data <-> tvsim_msgs messages, one pair per message; every float64 passes unchanged.

``to_msg(obj, stamp_ns, seq)`` builds the message with its header; ``from_msg(msg)`` gives the
wire dataclass back. Round trips are exact (tests), which is what makes the lockstep graph
equal to the in-process runner.
"""

from __future__ import annotations

from operator import attrgetter
from typing import Any

from tvsim.models.fadec.control_law import FadecOutput
from tvsim.sim.wire import (
    STATIONS, ActuatorOut, EngineOut, FlightOut, LoadsOut, NozzleCmdOut, NozzleStateOut, StrokesOut,
)

__all__ = ["to_msg", "from_msg", "stamp_of", "set_header", "MESSAGE_OF"]

MESSAGE_OF = {
    FlightOut: "FlightCondition", EngineOut: "EngineState", FadecOutput: "FadecCommand",
    NozzleCmdOut: "NozzleCommand", StrokesOut: "ActuatorCommand", ActuatorOut: "ActuatorState",
    NozzleStateOut: "NozzleState", LoadsOut: "ActuatorLoads",
}


_CHANNEL_FIELDS = attrgetter("channel", "position_m", "velocity_m_s", "p_a_pa", "p_b_pa", "spool_m", "sensor_m",
                             "load_force_n", "command_m", "current_a", "status")  # an ActuatorChannel, as ActuatorOut's fields


def _msgs():
    import tvsim_msgs.msg as m

    return m


def set_time(t: Any, stamp_ns: int) -> Any:
    """Fill a builtin_interfaces/Time (a header's stamp, a Clock's clock) from int ns."""
    t.sec, t.nanosec = int(stamp_ns // 1_000_000_000), int(stamp_ns % 1_000_000_000)
    return t


def set_header(msg: Any, stamp_ns: int, seq: int, frame: str = "") -> Any:
    """Fill header.stamp (from int ns), header.frame_id and seq."""
    set_time(msg.header.stamp, stamp_ns)
    msg.header.frame_id = frame
    msg.seq = int(seq)
    return msg


def stamp_of(msg: Any) -> int:
    """header.stamp as int ns."""
    return int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)


def _fill(msg: Any, values: dict) -> Any:
    for k, v in values.items():
        setattr(msg, k, v)
    return msg


def to_msg(obj: Any, stamp_ns: int, seq: int) -> Any:
    """The message of a wire object (see :data:`MESSAGE_OF`)."""
    m = _msgs()
    if isinstance(obj, FlightOut):
        msg = _fill(m.FlightCondition(), {"altitude_m": obj.altitude_m, "mach": obj.mach, "pla_deg": obj.pla_deg,
                                          "t_amb_k": obj.t_amb_k, "p_amb_pa": obj.p_amb_pa, "dt_isa_k": obj.dt_isa_k,
                                          "vector_cmd_deg": obj.vector_cmd_deg})
    elif isinstance(obj, EngineOut):
        d = {k: getattr(obj, k) for k in ("nl_rpm", "nh_rpm", "nl_rel", "nh_rel", "wf_main_kg_s", "wf_ab_kg_s",
                                          "airflow_kg_s", "bypass_ratio", "thrust_gross_n", "thrust_net_n",
                                          "thrust_axial_n", "thrust_normal_n", "tsfc_kg_n_s", "sm_fan_pct",
                                          "sm_hpc_pct", "t41_k", "npr", "a8_eff_m2", "solver_residual",
                                          "solver_iterations", "solver_converged")}
        d.update(station_names=list(STATIONS), tt_k=list(obj.tt_k), pt_pa=list(obj.pt_pa), w_kg_s=list(obj.w_kg_s),
                 far=list(obj.far))
        msg = _fill(m.EngineState(), d)
    elif isinstance(obj, FadecOutput):
        mode = m.FadecCommand.MODE_AFTERBURNER if obj.ab_lit else m.FadecCommand.MODE_DRY
        msg = _fill(m.FadecCommand(), {"wf_main_cmd_kg_s": obj.wf_kg_s, "wf_ab_cmd_kg_s": obj.wf_ab_kg_s,
                                       "a8_cmd_m2": obj.a8_cmd_m2, "vector_cmd_deg": obj.vector_cmd_deg,
                                       "nh_demand_rpm": obj.nh_demand_rpm, "nl_demand_rpm": obj.nl_demand_rpm,
                                       "mode": mode, "limiter_flags": int(obj.flags),
                                       "fuel_loop_in_control": obj.in_control})
    elif isinstance(obj, NozzleCmdOut):
        msg = _fill(m.NozzleCommand(), {"a8_m2": obj.a8_m2, "a9_m2": obj.a9_m2, "vector_deg": obj.vector_deg})
    elif isinstance(obj, StrokesOut):
        s = obj.strokes_m
        msg = _fill(m.ActuatorCommand(), {"a8_upper_m": s[0], "a8_lower_m": s[1], "a9_upper_m": s[2], "a9_lower_m": s[3]})
    elif isinstance(obj, ActuatorOut):
        msg = m.ActuatorState()
        chans = []
        for i, ch in enumerate(obj.channels):
            chans.append(_fill(m.ActuatorChannel(), {
                "channel": int(ch), "position_m": obj.position_m[i], "velocity_m_s": obj.velocity_m_s[i],
                "p_a_pa": obj.p_a_pa[i], "p_b_pa": obj.p_b_pa[i], "spool_m": obj.spool[i], "sensor_m": obj.sensor_m[i],
                "load_force_n": obj.load_force_n[i], "command_m": obj.command_m[i], "current_a": obj.current_a[i],
                "status": int(obj.status[i])}))
        msg.channels = chans
    elif isinstance(obj, NozzleStateOut):
        msg = _fill(m.NozzleState(), {k: getattr(obj, k) for k in (
            "a8_m2", "a9_m2", "h8_m", "h9_m", "conv_angle_upper_rad", "conv_angle_lower_rad", "div_angle_upper_rad",
            "div_angle_lower_rad", "throat_tilt_rad", "vector_geom_deg", "vector_eff_deg", "c_a8e", "c_thr")})
        msg.limit_flags = int(obj.limit_flags)
    elif isinstance(obj, LoadsOut):
        f = obj.actuator_force_n
        msg = _fill(m.ActuatorLoads(), {
            "altitude_m": obj.altitude_m, "mach": obj.mach, "pla_deg": obj.pla_deg, "vector_deg": obj.vector_deg,
            "npr": obj.npr, "conv_force_upper_n": obj.conv_force_n[0], "conv_force_lower_n": obj.conv_force_n[1],
            "conv_centre_upper_m": obj.conv_centre_m[0], "conv_centre_lower_m": obj.conv_centre_m[1],
            "div_force_upper_n": obj.div_force_n[0], "div_force_lower_n": obj.div_force_n[1],
            "div_centre_upper_m": obj.div_centre_m[0], "div_centre_lower_m": obj.div_centre_m[1],
            "f_a8_upper_n": f[0], "f_a8_lower_n": f[1], "f_a9_upper_n": f[2], "f_a9_lower_n": f[3],
            "c_thr": obj.c_thr, "vector_eff_rad": obj.vector_eff_rad})
    else:
        raise TypeError(f"no message for {type(obj).__name__}")
    return set_header(msg, stamp_ns, seq)


def from_msg(msg: Any) -> Any:
    """The wire object of a message."""
    name = type(msg).__name__
    if name == "FlightCondition":
        return FlightOut(msg.altitude_m, msg.mach, msg.pla_deg, msg.t_amb_k, msg.p_amb_pa, msg.dt_isa_k, msg.vector_cmd_deg)
    if name == "EngineState":
        if list(msg.station_names) != list(STATIONS):
            raise ValueError(f"EngineState.station_names: must be {list(STATIONS)} (got {list(msg.station_names)})")
        return EngineOut(msg.nl_rpm, msg.nh_rpm, msg.nl_rel, msg.nh_rel, msg.wf_main_kg_s, msg.wf_ab_kg_s,
                         tuple(msg.tt_k), tuple(msg.pt_pa), tuple(msg.w_kg_s), tuple(msg.far), msg.airflow_kg_s,
                         msg.bypass_ratio, msg.thrust_gross_n, msg.thrust_net_n, msg.thrust_axial_n,
                         msg.thrust_normal_n, msg.tsfc_kg_n_s, msg.sm_fan_pct, msg.sm_hpc_pct, msg.t41_k, msg.npr,
                         msg.a8_eff_m2, msg.solver_residual, int(msg.solver_iterations), bool(msg.solver_converged))
    if name == "FadecCommand":
        return FadecOutput(msg.wf_main_cmd_kg_s, msg.wf_ab_cmd_kg_s, msg.a8_cmd_m2, msg.vector_cmd_deg,
                           msg.nh_demand_rpm, msg.nl_demand_rpm, msg.fuel_loop_in_control, int(msg.limiter_flags),
                           msg.mode == msg.MODE_AFTERBURNER)
    if name == "NozzleCommand":
        return NozzleCmdOut(msg.a8_m2, msg.a9_m2, msg.vector_deg)
    if name == "ActuatorCommand":
        return StrokesOut((msg.a8_upper_m, msg.a8_lower_m, msg.a9_upper_m, msg.a9_lower_m))
    if name == "ActuatorState":
        cols = tuple(zip(*map(_CHANNEL_FIELDS, msg.channels))) or ((),) * 11  # one tuple per field, channels in order
        return ActuatorOut(tuple(map(int, cols[0])), *cols[1:10], tuple(map(int, cols[10])))
    if name == "NozzleState":
        return NozzleStateOut(msg.a8_m2, msg.a9_m2, msg.h8_m, msg.h9_m, msg.conv_angle_upper_rad, msg.conv_angle_lower_rad,
                              msg.div_angle_upper_rad, msg.div_angle_lower_rad, msg.throat_tilt_rad, msg.vector_geom_deg,
                              msg.vector_eff_deg, msg.c_a8e, msg.c_thr, int(msg.limit_flags))
    if name == "ActuatorLoads":
        return LoadsOut(msg.altitude_m, msg.mach, msg.pla_deg, msg.vector_deg, msg.npr,
                        (msg.conv_force_upper_n, msg.conv_force_lower_n), (msg.conv_centre_upper_m, msg.conv_centre_lower_m),
                        (msg.div_force_upper_n, msg.div_force_lower_n), (msg.div_centre_upper_m, msg.div_centre_lower_m),
                        (msg.f_a8_upper_n, msg.f_a8_lower_n, msg.f_a9_upper_n, msg.f_a9_lower_n), msg.c_thr,
                        msg.vector_eff_rad)
    raise TypeError(f"no wire type for message {name}")
