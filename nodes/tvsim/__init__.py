"""tvsim: real-time simulation of a 2DCD thrust-vectoring nozzle, its actuators and turbofan.

The physics lives in :mod:`tvsim.models` (no ROS import); :mod:`tvsim.bus` holds the FADEC
bus definition (topic table, message definitions, ICD); the rclpy adapters and tools come on
top. Run ``./tvsim --help`` for the command line.
"""

__all__ = ["__version__"]

__version__ = "0.1.0"
