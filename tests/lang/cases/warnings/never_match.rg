rg 1
grammar g
start s
node s, ghost
terminal node link

rule finish: s => link
rule haunt: ghost => link
