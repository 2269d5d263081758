rg 1
node s
terminal node link
max_steps 0
max_steps 3
rule r: s => link
