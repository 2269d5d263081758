"""Small grammars that several test folders use, written once."""

#: Two interchangeable legs: the case the generating polynomials leave to the state search.
TWINS = """rg 1
grammar twins
start s
node s, leg
terminal node link
terminal edge joint
link l1 { length: 0.1 m }
link l2 { length: 0.2 m }
joint j1 { type: hinge }
rule make { lhs { s: s } rhs { s: l1  x: leg  y: leg  s -> x  s -> y } }
rule end1 { lhs { leg: leg  p -> leg } rhs { p  n: l1  p -> n: j1 } }
rule end2 { lhs { leg: leg  p -> leg } rhs { p  n: l2  p -> n: j1 } }
"""
