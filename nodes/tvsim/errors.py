"""Exception types of tvsim. Each derives from :class:`TvsimError` and a builtin."""

__all__ = ["TvsimError", "ConfigError", "BusError", "CdrError", "DomainError", "BadBag", "DomainInUse"]


class TvsimError(Exception):
    """Root of every error tvsim raises on purpose (never a bare traceback to the user)."""

    exit_code = 1


class ConfigError(TvsimError, ValueError):
    """A configuration file is missing, unreadable or out of its allowed range.

    The message is one line: ``FILE: KEY: what is allowed (got VALUE)``.
    """

    exit_code = 2


class BusError(TvsimError, RuntimeError):
    """A bus-level failure: a message type that cannot be imported, a DDS timeout."""

    exit_code = 3


class CdrError(TvsimError, ValueError):
    """Bytes that are not a message of the expected type (truncated, a length past the end, bad UTF-8):
    a node counts such a sample as rejected (tvsim/bus/cdr.py)."""

    exit_code = 2


class DomainError(TvsimError, ValueError):
    """A model cannot be evaluated at these inputs: they lie outside its physical domain (a pose the
    linkage cannot reach, for example). A node rejects and counts the step and holds its outputs."""

    exit_code = 2


class BadBag(TvsimError, ValueError):
    """A file or folder that is not a readable tvsim bag (the message says why)."""

    exit_code = 2


class DomainInUse(TvsimError, RuntimeError):
    """Another run holds the ROS domain (tvsim/domains.py)."""

    exit_code = 2
