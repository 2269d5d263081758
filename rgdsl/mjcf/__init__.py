"""rgdsl.mjcf."""
