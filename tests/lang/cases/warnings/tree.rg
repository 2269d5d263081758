rg 1
grammar g
start s
node s
terminal node link
terminal edge joint
link l { length: 0.1 m }
joint j { type: fixed }

rule two_parents {
  lhs { a: s }
  rhs {
    a: l
    b: l
    c: l
    a -> c: j
    b -> c: j
    a -> b: j
  }
}

rule cycle {
  lhs { a: s }
  rhs {
    a: l
    b: l
    a -> b: j
    b -> a: j
  }
}
