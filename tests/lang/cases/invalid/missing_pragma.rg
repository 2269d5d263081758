grammar g
start s
node s
terminal node link
rule r: s => link
