rg 1
grammar g
start robot
node robot, body
edge body_joint
terminal node link
terminal edge joint

link segment { lenght: 0.1 m, radius: 0.02 m }
joint hinge_joint { type: hinge }

rule r1 {
  lhs { robot: robt }
  rhs {
    robot: body
    tail: segmnt
    robot -> tail: body_jiont
  }
}
rule r2: bdy => segment
rule r3: body => segmint
