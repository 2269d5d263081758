# leading comment
rg 1 # version

# header
grammar comments # name
start s

node s # the seed
terminal node link # links

link l {
  # inside a block
  length: 0.2 m, # trailing in block
  radius: 0.02 m,
}

rule r { # after brace
  lhs { s: s } # trailing lhs
  rhs {
    # before a statement
    s: l
  }
  # before the closing brace
}
# at the end
