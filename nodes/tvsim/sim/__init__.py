"""Scenarios and the in-process multi-rate runner (the reference of the node graph)."""
