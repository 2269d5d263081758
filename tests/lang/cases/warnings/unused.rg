rg 1
grammar g
start s
node s, spare
edge spare_edge
terminal node link
link used { length: 0.1 m }
link unused_type { length: 0.2 m }

rule finish: s => used
