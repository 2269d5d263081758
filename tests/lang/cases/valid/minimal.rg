rg 1
grammar minimal
start seed

node seed
terminal node link

rule grow: seed => link
