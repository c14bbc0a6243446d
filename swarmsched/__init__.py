"""swarmsched: plan the operations of small satellites.

Geometry (orbits, Sun, shadow, beta, access) is precomputed once; attitude
profiles turn it into solar power per operational mode; a linear, mixed-integer
or conic program then picks mode duty cycles and downlink rates, and an
independent simulator replays every plan.
"""
from swarmsched.errors import InputError, Problem

__version__ = "0.1.0"
__all__ = ["InputError", "Problem", "__version__"]
