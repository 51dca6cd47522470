"""A study: the paper's actuator test (section V-C) over the actuator's unstated parameters.

The upper A8 actuator holds its command at ground PLA 110 while its load follows a 0 -> 20 -> 0 deg
deflection in RAMP seconds each way (tvsim.sim.actuator_test); printed is the fluctuation over the
commanded displacement, the paper's 1.225 % definition, for one parameter changed at a time from
config/actuator/default.yaml. Run: ./tvsim exec python examples/actuator_test_envelope.py
(some 10 s). docs/ACTUATORS.md shows and reads the table.
"""

from __future__ import annotations

from tvsim.loaders import load_actuators, load_engine, load_nozzle
from tvsim.models.engine.cycle import CycleModel
from tvsim.models.hydraulics.bank import ActuatorBank
from tvsim.sim.actuator_test import load_disturbance
from tvsim.sim.runner import installed

RAMPS_S = (0.5, 0.05, 0.01)  # 40 deg/s (the test's default), 400 deg/s, nearly a step


def _a8(cfg, **changes):
    """``cfg`` with the A8 actuator's controller, valve or own fields changed."""
    t = cfg.types.a8
    ctl = {k: v for k, v in changes.items() if k in type(t.controller).model_fields}
    vlv = {k: v for k, v in changes.items() if k in type(t.valve).model_fields}
    own = {k: v for k, v in changes.items() if k not in ctl and k not in vlv}
    t = t.model_copy(update={**own, "controller": t.controller.model_copy(update=ctl),
                             "valve": t.valve.model_copy(update=vlv)})
    return cfg.model_copy(update={"types": cfg.types.model_copy(update={"a8": t})})


def _bulk(cfg, pa: float):
    return cfg.model_copy(update={"fluid": cfg.fluid.model_copy(update={"bulk_modulus_pa": pa})})


def cases(base) -> list[tuple[str, object]]:
    kp, ki = base.types.a8.controller.kp_a_m, base.types.a8.controller.ki_a_m_s
    return [
        ("default", base),
        ("loop gains x0.3", _a8(base, kp_a_m=0.3 * kp, ki_a_m_s=0.3 * ki)),
        ("loop gains x3", _a8(base, kp_a_m=3 * kp, ki_a_m_s=3 * ki)),
        ("P only", _a8(base, ki_a_m_s=0.0)),
        ("P only, kp x0.3", _a8(base, kp_a_m=0.3 * kp, ki_a_m_s=0.0)),
        ("valve underlap 0 (zero lap)", _a8(base, underlap=0.0)),
        ("valve underlap 0.01", _a8(base, underlap=0.01)),
        ("bulk modulus 0.6 GPa", _bulk(base, 0.6e9)),
        ("bulk modulus 1.6 GPa", _bulk(base, 1.6e9)),
        ("dead volume x4", _a8(base, dead_volume_m3=4 * base.types.a8.dead_volume_m3)),
    ]


def main() -> None:
    em, noz, base = CycleModel(*load_engine()), load_nozzle(), load_actuators()
    print("| parameter | " + " | ".join(f"ramp {r:g} s" for r in RAMPS_S) + " |")
    print("|---|" + "---|" * len(RAMPS_S))
    for name, cfg in cases(base):
        bank = ActuatorBank(installed(cfg, noz))
        cells = [load_disturbance(bank, em, noz, "ground_pla110", 20.0, r, 0)[0]["fluctuation_pct_of_command"]
                 for r in RAMPS_S]
        print(f"| {name} | " + " | ".join(f"{c:.3f} %" for c in cells) + " |", flush=True)


if __name__ == "__main__":
    main()
