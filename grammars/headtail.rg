rg 1
# The January 2021 RoboGrammar grammar (22 rules), used by the original's RL baselines: the
# standard grammar plus limbs on the head and the tail (the paper's r6 and r7). Unlike
# standard.rg it finishes body segments and limb links by replacing the nonterminal node with
# a new link and moving both its parent and its child edges to it (`as parent_edges`,
# `as child_edges`), so those rules need the node to have a child.

grammar headtail
start robot
max_steps 40

node robot, head, body, tail, limb, limb_link
edge body_joint, limb_joint

terminal node link
terminal edge joint

link body_segment { length: 0.15 m, radius: 0.045 m, density: 3 kg/m }
link limb_mount { length: 0.1 m, radius: 0.025 m }
link normal_limb_link { length: 0.1 m, radius: 0.025 m }
link long_limb_link { length: 0.15 m, radius: 0.025 m }

joint mount_joint { type: fixed, offset: 0.5, rotation: 90 deg about [0, 1, 0] }
# A tail limb continues straight out of the end of the last body segment.
joint tail_mount_joint { type: fixed, offset: 1 }
# A head limb starts at the front end of the first segment, turned to point forward.
joint head_mount_joint { type: fixed, offset: 0, rotation: 180 deg about [0, 1, 0] }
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

# r2: replace a body by a finished segment carrying a mirrored pair of limbs; the body's
# parent and child edges are moved onto the new segment.
rule make_body_with_legs {
  lhs {
    body: body
    parent -> body as parent_edges
    body -> child as child_edges
  }
  rhs {
    body_link: body_segment
    limb_mount: limb_mount
    limb_link: limb_link
    limb: limb
    parent -> body_link as parent_edges
    body_link -> child as child_edges
    body_link -> limb_mount: mount_joint mirrored
    limb_mount -> limb_link: limb_joint
    limb_link -> limb
  }
}

# r3: replace a body by a finished segment without limbs.
rule make_body_without_legs {
  lhs {
    body: body
    parent -> body as parent_edges
    body -> child as child_edges
  }
  rhs {
    body_link: body_segment
    parent -> body_link as parent_edges
    body_link -> child as child_edges
  }
}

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

# r6: the tail becomes a limb mounted on the end of the last segment.
rule make_tail_limb {
  lhs {
    tail: tail
    parent -> tail
  }
  rhs {
    limb_link: limb_link
    limb: limb
    limb_mount: limb_mount
    parent -> limb_mount: tail_mount_joint
    limb_mount -> limb_link: limb_joint
    limb_link -> limb
  }
}

# r7: the head becomes a limb mounted on the front of the first segment.
rule make_head_limb {
  lhs {
    head: head
    head -> child
  }
  rhs {
    limb_link: limb_link
    limb: limb
    limb_mount: limb_mount
    child -> limb_mount: head_mount_joint
    limb_mount -> limb_link: limb_joint
    limb_link -> limb
  }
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

# r10, r11: replace a limb link by a finished link, moving its parent and child edges.
rule make_normal_limb_link {
  lhs {
    limb_link: limb_link
    parent -> limb_link as parent_edges
    limb_link -> child as child_edges
  }
  rhs {
    new_link: normal_limb_link
    parent -> new_link as parent_edges
    new_link -> child as child_edges
  }
}

rule make_long_limb_link {
  lhs {
    limb_link: limb_link
    parent -> limb_link as parent_edges
    limb_link -> child as child_edges
  }
  rhs {
    new_link: long_limb_link
    parent -> new_link as parent_edges
    new_link -> child as child_edges
  }
}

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
