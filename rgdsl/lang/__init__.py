"""rgdsl.lang."""
