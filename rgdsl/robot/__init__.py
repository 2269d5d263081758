"""rgdsl.robot: the kinematic tree a design graph unfolds into."""

from __future__ import annotations

from rgdsl.robot.build import build_robot, find_root
from rgdsl.robot.mass import is_body_link, normalize_mass
from rgdsl.robot.model import Link, Robot

__all__ = ["Link", "Robot", "build_robot", "find_root", "is_body_link", "normalize_mass"]
