rg 1
grammar g
start s
node s
edge e
terminal node link, stone
terminal edge joint

link ambiguous { length: 1 m }
link bad_symbol: s { length: 1 m }
link missing_base from nothing { length: 1 m }
joint wrong_base from ok { type: fixed }
link ok: link { length: 1 m }
link loop_a: link from loop_b { length: 1 m }
link loop_b: link from loop_a { length: 2 m }
joint needs_joint: stone { type: fixed }

rule r: s => ok
