rg 1
grammar g
start s
node s, t, s
edge t
terminal node link
link t { length: 1 m }
link l { length: 1 m, length: 2 m }

rule r: s => l
rule r: s => link
