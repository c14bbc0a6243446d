"""Orbital geometry precompute: propagation, frames, Sun and shadow, beta, access, events."""
from swarmsched.geometry.access import AccessWindow, Eclipse, TargetPass
from swarmsched.geometry.precompute import (
                                            Geometry,
                                            Station,
                                            Target,
                                            compute_geometry,
                                            compute_geometry_for,
                                            geometry_frame,
)
from swarmsched.geometry.timegrid import TimeGrid

__all__ = ["AccessWindow", "Eclipse", "TargetPass", "Geometry", "Station", "Target",
           "TimeGrid", "compute_geometry", "compute_geometry_for", "geometry_frame"]
