rg 1
grammar g
start s
node s, t
terminal node link

rule grow {
  lhs { a: s }
  rhs {
    a: link
    b: t
    a -> b
  }
}
rule cut {
  lhs {
    b: t
    p -> b as parent_edge
  }
  rhs { p }
}
