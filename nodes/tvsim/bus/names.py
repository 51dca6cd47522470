"""A graph's ROS namespace (``./tvsim run --namespace NS``): every process of the run reads it from the
environment and puts the bus table's names under it, so two graphs share a ROS domain apart. No ROS here."""

from __future__ import annotations

import os

__all__ = ["NAMESPACE_ENV", "check_namespace", "namespace", "ros_name"]

NAMESPACE_ENV = "TVSIM_NAMESPACE"  # a graph's ROS namespace (./tvsim run/node --namespace): every process of the run reads it


def check_namespace(ns: str) -> str:
    """``ns`` without slashes if it is a ROS namespace token (letters, digits, underscores, not starting with a
    digit); ValueError otherwise."""
    token = ns.strip("/")
    if token and not (token.replace("_", "a").isalnum() and token.isascii() and not token[0].isdigit()):
        raise ValueError(f"--namespace {ns!r}: letters, digits and underscores, not starting with a digit (e.g. rig_a)")
    return token


def namespace() -> str:
    """This process's graph namespace token ('' for none)."""
    return check_namespace(os.environ.get(NAMESPACE_ENV, ""))


def ros_name(name: str) -> str:
    """A bus-table name (topic or service, absolute) in this process's graph namespace: /NS/name, or name."""
    ns = namespace()
    return f"/{ns}{name}" if ns else name
