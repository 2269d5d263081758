rg 1
grammar g
start s
node s, t
terminal node link
terminal edge joint
joint j { type: fixed }

rule split {
  lhs { a: s }
  rhs {
    a: t
    b: t
    a -> b: j
  }
}
# Adds a parent to `b` without consuming the parent it already has.
rule adopt {
  lhs {
    a: t
    b: t
  }
  rhs {
    a: link
    b: link
    a -> b: j
  }
}
rule finish: t => link
