rg 1
grammar g
start s
node s
terminal node link
rule r {
  lhs { s: s }
  rhs { s: li