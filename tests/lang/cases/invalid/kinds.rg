rg 1
grammar g
start link
node s
edge e
terminal node link
terminal edge joint
link l { length: 0.1 m }
joint j { type: fixed }

rule edge_symbol_on_node: s => e
rule joint_type_on_node: s => j
rule link_type_on_edge: e => l
rule type_in_pattern {
  lhs { a: l }
  rhs { a }
}
rule node_symbol_on_edge {
  lhs {
    a: s
    a -> b: s
  }
  rhs { a }
}
