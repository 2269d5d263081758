rg 1
# A crawler: a chain of body segments, each with a mirrored pair of one-link legs.
grammar crawler
start robot
max_steps 30

node robot, body, tail, leg
edge body_joint, leg_joint
terminal node link
terminal edge joint

link segment { length: 0.15 m, radius: 0.045 m, density: 3 kg/m }
link hip { length: 0.1 m, radius: 0.025 m }
link shin { length: 0.12 m, radius: 0.025 m }

joint hip_joint { type: fixed, offset: 0.5, rotation: 90 deg about [0, 1, 0] }
joint rigid { type: fixed }
joint bend { type: hinge, axis: [0, 0, 1] }
joint roll { type: hinge, axis: [1, 0, 0] }
joint swing { type: hinge, axis: [0, 1, 0] }
joint lift { type: hinge, axis: [0, 0, 1] }
joint lift_forward { type: hinge, rotation: 60 deg about [0, 0, 1], axis: [0, 0, 1] }

rule make_robot {
  lhs { robot: robot }
  rhs {
    body: body
    tail: tail
    body -> tail: body_joint
  }
}

# Insert a body segment before the tail: the chain grows at its end, one segment at a time.
rule append_body {
  lhs {
    tail: tail
    parent -> tail as parent_edges
  }
  rhs {
    tail: tail
    body: body
    parent -> body as parent_edges
    body -> tail: body_joint
  }
}

rule end_tail {
  lhs {
    tail: tail
    parent -> tail
  }
  rhs { parent }
}

rule body_with_legs {
  lhs { body: body }
  rhs {
    body: segment
    hip: hip
    leg: leg
    body -> hip: hip_joint mirrored
    hip -> leg: leg_joint
  }
}

rule body_without_legs: body => segment
rule make_shin: leg => shin

rule rigid_body_joint: body_joint => rigid
rule bend_body_joint: body_joint => bend

rule roll_leg: leg_joint => roll
rule swing_leg: leg_joint => swing
rule lift_leg: leg_joint => lift
rule lift_leg_forward: leg_joint => lift_forward
