"""Adaptive NN impedance control for SEA-driven robots (after Yu et al., 2020), from Python.

The Rust controller (`impedance-ctrl`), the two-link arm model (`sea-dynamics`), the
closed-loop scenarios and their sweeps (`sea-sim`), from the extension module
`sea_impedance._native`; :mod:`sea_impedance.sweep` runs a sweep locally or on Dask. Every
error of the Rust library is raised as :class:`Error`, with its message.
"""

from ._native import Arm, Controller, Error, Network, Scenario, SweepPlan, __version__

__all__ = ["Arm", "Controller", "Error", "Network", "Scenario", "SweepPlan", "__version__"]
