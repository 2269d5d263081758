"""rgdsl: robot design with graph grammars."""
