"""The rgc command-line app."""
