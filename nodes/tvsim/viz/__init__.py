"""Visualisation: Rerun recordings."""
