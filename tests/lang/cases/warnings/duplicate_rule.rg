rg 1
grammar g
start s
node s
terminal node link
link a { length: 0.1 m }
link b { length: 0.1 m }

rule finish_a: s => a
# Same content under another name (type names do not matter).
rule finish_b: s => b
