"""The sections of an experiment file, one frozen dataclass per component: its fields are
the section's keys (:func:`swarm_mj.config.fields.key`), and the component receives the
dataclass as it is (``cfg.motion`` is a :class:`MotionSettings`).

:data:`SECTIONS` maps each section name to its dataclass, in file order; the schema, the
validation, the key reference and ``config.json`` are derived from it.
"""

from __future__ import annotations

from swarm_mj.config.sections.faults import (
    FaultsSettings,
    NoiseSettings,
    RepairSettings,
    TrackingSettings,
)
from swarm_mj.config.sections.locomotion import LocomotionSettings, ObjectsSettings
from swarm_mj.config.sections.motion import MotionSettings, RecruitSettings
from swarm_mj.config.sections.world import (
    ExperimentSettings,
    GenomeSettings,
    MediumSettings,
    StopSettings,
    WorldSettings,
)

SECTIONS: dict[str, type] = {
    "experiment": ExperimentSettings,
    "genome": GenomeSettings,
    "world": WorldSettings,
    "medium": MediumSettings,
    "motion": MotionSettings,
    "recruit": RecruitSettings,
    "faults": FaultsSettings,
    "repair": RepairSettings,
    "noise": NoiseSettings,
    "tracking": TrackingSettings,
    "objects": ObjectsSettings,
    "locomotion": LocomotionSettings,
    "stop": StopSettings,
}

__all__ = ["SECTIONS", "ExperimentSettings", "FaultsSettings", "GenomeSettings",
           "LocomotionSettings", "MediumSettings", "MotionSettings", "NoiseSettings",
           "ObjectsSettings", "RecruitSettings", "RepairSettings", "StopSettings",
           "TrackingSettings", "WorldSettings"]
