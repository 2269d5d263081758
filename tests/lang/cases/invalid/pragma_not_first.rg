grammar g
rg 2
start s
node s
terminal node link
rule r: s => link
