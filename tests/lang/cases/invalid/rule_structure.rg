rg 1
grammar g
start s
node s, n
edge e
terminal node link
terminal edge joint
link l { length: 0.1 m }
joint j { type: fixed }

rule created_without_symbol {
  lhs { a: s }
  rhs {
    a: n
    a -> b: e
  }
}

rule lhs_attributes {
  lhs {
    a: s { length: 1 m }
    a -> b: e mirrored
  }
  rhs { a }
}

rule preserved_with_type {
  lhs {
    a: s
    p -> a as in_edges
  }
  rhs {
    a: n
    p -> a: j as in_edges
  }
}

rule preserve_unknown {
  lhs { a: s }
  rhs {
    a: n
    b: n
    a -> b as nothing
  }
}

rule empty_lhs {
  lhs { }
  rhs { a: n }
}

rule twice {
  lhs { a: s }
  rhs {
    a: n
    a: l
  }
}

rule attrs_on_nonterminal {
  lhs { a: s }
  rhs {
    a { length: 1 m }
    b: n { radius: 1 m }
    a -> b { offset: 0.5 }
    a -> c: j { mirror: true } mirrored
    c: l
  }
}

rule finish: n => l
