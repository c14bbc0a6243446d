"""Scenario and spacecraft model files: schema, loading, validation."""
from swarmsched.scenario.load import file_kind, load_model, load_scenario, validate_file
from swarmsched.scenario.schema import (
                                        ATTITUDE_PROFILES,
                                        Battery,
                                        BodyFrame,
                                        Component,
                                        DataSystem,
                                        Elements,
                                        GroundStation,
                                        Mode,
                                        Omm,
                                        Orbit,
                                        Panel,
                                        Radio,
                                        ReferenceArray,
                                        Scenario,
                                        Segment,
                                        SolarArray,
                                        SpacecraftEntry,
                                        SpacecraftModel,
                                        Target,
                                        Timeline,
                                        json_schemas,
)

__all__ = ["load_scenario", "load_model", "validate_file", "file_kind", "json_schemas", "ATTITUDE_PROFILES",
           "Scenario", "SpacecraftEntry", "Orbit", "Elements", "Omm", "GroundStation", "Target",
           "SpacecraftModel", "Component", "Mode", "Timeline", "Segment", "BodyFrame", "SolarArray",
           "Panel", "ReferenceArray", "Battery", "Radio", "DataSystem"]
