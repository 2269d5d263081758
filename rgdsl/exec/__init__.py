"""rgdsl.exec."""
