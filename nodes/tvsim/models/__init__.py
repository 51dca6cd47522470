"""The physics of tvsim: plain Python + numpy/scipy, no ROS import, no I/O.

Subpackages: :mod:`gas` (thermodynamic properties and gas dynamics), :mod:`engine`
(turbofan components, maps, design point, steady and transient solver), and
:mod:`atmosphere` (ISA).
"""
