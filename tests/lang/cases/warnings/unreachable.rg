rg 1
grammar g
start s
node s, island, other
terminal node link

rule finish: s => link
# `island` is produced only from `other`, which nothing produces from the start.
rule make_island: other => island
rule finish_island: island => link
