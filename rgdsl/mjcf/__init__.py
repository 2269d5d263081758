"""rgdsl.mjcf: Robot (+ terrain) → MuJoCo model, through ``mujoco.MjSpec``.

``to_spec`` / ``to_xml_string`` / ``compile_model`` emit and compile; ``check_self_collision``
and ``check_design`` find designs the original would reject. MuJoCo is imported lazily, so
importing this package is cheap. See ``docs/mjcf.md``.
"""

from __future__ import annotations

from rgdsl.mjcf.actuators import ActuatorConfig
from rgdsl.mjcf.compile import (
    InvalidDesign,
    check_design,
    check_self_collision,
    compile_model,
    compile_spec,
)
from rgdsl.mjcf.contact import CONTACT_MODELS, ContactConfig
from rgdsl.mjcf.emit import link_poses, to_spec, to_xml_string
from rgdsl.mjcf.names import LinkOrigin, provenance, rigid_groups

__all__ = [
    "CONTACT_MODELS",
    "ActuatorConfig",
    "ContactConfig",
    "InvalidDesign",
    "LinkOrigin",
    "check_design",
    "check_self_collision",
    "compile_model",
    "compile_spec",
    "link_poses",
    "provenance",
    "rigid_groups",
    "to_spec",
    "to_xml_string",
]
