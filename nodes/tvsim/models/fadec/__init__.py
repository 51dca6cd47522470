"""FADEC control law: schedules, velocity-form PI loops, min/max selection, limits."""
