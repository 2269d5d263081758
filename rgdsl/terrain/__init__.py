"""rgdsl.terrain."""
