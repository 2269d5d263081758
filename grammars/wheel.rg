rg 1
# The standard grammar plus wheels: rule 20 may end a limb with a wheel, a short wide
# cylinder on a velocity-controlled hinge (the only velocity-controlled joint of the
# original grammars). Rules 0-19 are those of standard.rg.

grammar wheel
start robot
max_steps 40

# Nonterminal symbols: rewritten until none is left.
node robot, head, body, tail, limb, limb_link
edge body_joint, limb_joint

# Terminal symbols: every finished link is a `link`, every finished joint a `joint`.
terminal node link
terminal edge joint

# Component types: presets of terminal attributes (unspecified ones keep the defaults).
link body_segment { length: 0.15 m, radius: 0.045 m, density: 3 kg/m }
link limb_mount { length: 0.1 m, radius: 0.025 m }
link normal_limb_link { length: 0.1 m, radius: 0.025 m }
link long_limb_link { length: 0.15 m, radius: 0.025 m }
link wheel { shape: cylinder, length: 0.05 m, radius: 0.1 m }

joint mount_joint { type: fixed, offset: 0.5, rotation: 90 deg about [0, 1, 0] }
joint fixed_body_joint { type: fixed }
joint roll_body_joint { type: hinge, axis: [1, 0, 0] }
joint swing_body_joint { type: hinge, axis: [0, 1, 0], color: [0, 0.5, 0] }
joint lift_body_joint { type: hinge, axis: [0, 0, 1] }
joint left_roll_limb_joint { type: hinge, rotation: -90 deg about [0, 1, 0], axis: [1, 0, 0] }
joint right_roll_limb_joint { type: hinge, rotation: 90 deg about [0, 1, 0], axis: [1, 0, 0] }
joint swing_limb_joint { type: hinge, axis: [0, 1, 0], color: [0, 0.5, 0] }
joint acute_lift_limb_joint { type: hinge, rotation: 120 deg about [0, 0, 1], axis: [0, 0, 1] }
joint obtuse_lift_limb_joint { type: hinge, rotation: 60 deg about [0, 0, 1], axis: [0, 0, 1] }
joint backwards_lift_limb_joint { type: hinge, rotation: -60 deg about [0, 0, 1], axis: [0, 0, 1] }
# The wheel spins about its own axis, continuing the last limb link's x axis.
joint wheel_joint { type: hinge, axis: [1, 0, 0], control: velocity }

# r0: the start symbol becomes head - body - tail.
rule make_robot {
  lhs { robot: robot }
  rhs {
    head: head
    body: body
    tail: tail
    head -> body: body_joint
    body -> tail: body_joint
  }
}

# r1: insert a body segment before the tail; the tail's incoming edges move to it.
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

# r2: a body segment with a mirrored pair of limbs.
rule make_body_with_legs {
  lhs { body: body }
  rhs {
    body: body_segment
    limb_mount: limb_mount
    limb_link: limb_link
    limb: limb
    body -> limb_mount: mount_joint mirrored
    limb_mount -> limb_link: limb_joint
    limb_link -> limb
  }
}

rule make_body_without_legs: body => body_segment

# r4: grow a limb by one link.
rule append_limb_link {
  lhs {
    limb: limb
    parent -> limb
  }
  rhs {
    limb: limb
    limb_link: limb_link
    parent -> limb_link: limb_joint
    limb_link -> limb
  }
}

rule end_limb {
  lhs {
    limb: limb
    parent -> limb
  }
  rhs { parent }
}

rule end_tail {
  lhs {
    tail: tail
    parent -> tail
  }
  rhs { parent }
}

rule end_head {
  lhs {
    head: head
    head -> child
  }
  rhs { child }
}

rule make_normal_limb_link: limb_link => normal_limb_link
rule make_long_limb_link: limb_link => long_limb_link

rule make_fixed_body_joint: body_joint => fixed_body_joint
rule make_roll_body_joint: body_joint => roll_body_joint
rule make_swing_body_joint: body_joint => swing_body_joint
rule make_lift_body_joint: body_joint => lift_body_joint

rule make_left_roll_limb_joint: limb_joint => left_roll_limb_joint
rule make_right_roll_limb_joint: limb_joint => right_roll_limb_joint
rule make_swing_limb_joint: limb_joint => swing_limb_joint
rule make_acute_lift_limb_joint: limb_joint => acute_lift_limb_joint
rule make_obtuse_lift_limb_joint: limb_joint => obtuse_lift_limb_joint
rule make_backwards_lift_limb_joint: limb_joint => backwards_lift_limb_joint

# r20: end a limb with a wheel instead of nothing.
rule end_limb_with_wheel {
  lhs {
    limb: limb
    parent -> limb
  }
  rhs {
    wheel: wheel
    parent -> wheel: wheel_joint
  }
}
