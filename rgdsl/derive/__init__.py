"""rgdsl.derive."""
