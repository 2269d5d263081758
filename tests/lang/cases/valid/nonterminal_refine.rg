rg 1
grammar nonterminal_refine
start a

node a, b
edge e, f
terminal node link
terminal edge joint

joint j { type: fixed }

rule split {
  lhs { x: a }
  rhs {
    x: b
    y: b
    x -> y: e
  }
}
rule rename: e => f
rule finish_edge: f => j
rule finish_node: b => link
