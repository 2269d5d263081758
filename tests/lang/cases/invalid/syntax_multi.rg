rg 1
grammar broken
start s
node s
terminal node link

link a { length: 1 m radius: 0.1 m }

rule one {
  lhs { s: s }
  rhs { s: a
}

rule two {
  lhs { s = s }
  rhs { }
}

rule three: s link

rule fine: s => a
