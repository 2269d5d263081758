"""rgdsl.store."""
