rg 1
# The main job's grammar (scripts/main-job.sh): the standard grammar's parts, arranged so that
# every design it makes has legs. It is NOT the paper's design space and makes no claim that
# a search finds walkers in general; it exists so that a few minutes of search on two cores
# show a robot that walks.
#
# Every design is a chain of two or three body segments, and every segment carries a mirrored
# pair of two-link legs. Each leg's hip swings it forward and back (a hinge about the vertical
# axis, which holds no weight while the leg is level) and its knee is one of four hinges;
# the search chooses the knee, the body joints and every link's length. Why: with the
# original's motor law, joints that hold the body up are soft, so a design walks only if it
# has a joint that moves each foot along the ground and one that lifts it, and a random design
# of the standard grammar rarely has both on enough legs (docs/search.md, "The main job").

grammar legged
start robot
max_steps 30

node robot, body, tail, limb_link
edge body_joint, knee
terminal node link
terminal edge joint

link body_segment { length: 0.15 m, radius: 0.045 m, density: 3 kg/m }
link limb_mount { length: 0.1 m, radius: 0.025 m }
link normal_limb_link { length: 0.1 m, radius: 0.025 m }
link long_limb_link { length: 0.15 m, radius: 0.025 m }

joint mount_joint { type: fixed, offset: 0.5, rotation: 90 deg about [0, 1, 0] }
joint fixed_body_joint { type: fixed }
joint roll_body_joint { type: hinge, axis: [1, 0, 0] }
joint swing_body_joint { type: hinge, axis: [0, 1, 0], color: [0, 0.5, 0] }
joint lift_body_joint { type: hinge, axis: [0, 0, 1] }
joint swing_limb_joint { type: hinge, axis: [0, 1, 0], color: [0, 0.5, 0] }
joint acute_lift_limb_joint { type: hinge, rotation: 120 deg about [0, 0, 1], axis: [0, 0, 1] }
joint obtuse_lift_limb_joint { type: hinge, rotation: 60 deg about [0, 0, 1], axis: [0, 0, 1] }
joint backwards_lift_limb_joint { type: hinge, rotation: -60 deg about [0, 0, 1], axis: [0, 0, 1] }

# Two body segments to start with, and a tail that may become a third.
rule make_robot {
  lhs { robot: robot }
  rhs {
    front: body
    back: body
    tail: tail
    front -> back: body_joint
    back -> tail: body_joint
  }
}

rule add_last_body: tail => body

rule end_tail {
  lhs {
    tail: tail
    parent -> tail
  }
  rhs { parent }
}

# A body segment with a mirrored pair of legs: mount, swinging hip, upper link, knee, lower link.
rule make_body_with_legs {
  lhs { body: body }
  rhs {
    body: body_segment
    hip: limb_mount
    upper: limb_link
    lower: limb_link
    body -> hip: mount_joint mirrored
    hip -> upper: swing_limb_joint
    upper -> lower: knee
  }
}

rule make_normal_limb_link: limb_link => normal_limb_link
rule make_long_limb_link: limb_link => long_limb_link

rule make_fixed_body_joint: body_joint => fixed_body_joint
rule make_roll_body_joint: body_joint => roll_body_joint
rule make_swing_body_joint: body_joint => swing_body_joint
rule make_lift_body_joint: body_joint => lift_body_joint

# The knee: one of the standard grammar's three lifting limb joints, or a second swing.
rule make_acute_knee: knee => acute_lift_limb_joint
rule make_obtuse_knee: knee => obtuse_lift_limb_joint
rule make_backwards_knee: knee => backwards_lift_limb_joint
rule make_swing_knee: knee => swing_limb_joint
