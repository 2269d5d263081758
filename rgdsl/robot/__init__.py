"""rgdsl.robot."""
