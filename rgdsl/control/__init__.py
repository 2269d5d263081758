"""rgdsl.control."""
