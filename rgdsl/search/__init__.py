"""rgdsl.search."""
