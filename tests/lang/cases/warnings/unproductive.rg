rg 1
grammar g
start s
node s, loop
terminal node link

# `loop` can only ever become `loop` again.
rule start_loop: s => loop
rule spin: loop => loop
rule finish: s => link
