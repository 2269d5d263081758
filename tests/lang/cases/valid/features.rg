rg 1
# Exercises most of the language: inheritance, explicit symbols, every unit, overrides,
# limits, mirror flags and both refinement kinds.
grammar features
start robot
max_steps 12

node robot, limb, foot
edge socket
terminal node link, wheel_link
terminal edge joint

link base_link: link { length: 20 cm, radius: 15 mm, density: 500 g/m, base: true }
link long_link: link from base_link { length: 0.3 m, base: false, color: [0.2, 0.2, 0.8] }
link wheel: wheel_link { shape: cylinder, length: 0.05 m, radius: 0.1 m, friction: 1.2 }
joint hip {
  type: hinge,
  offset: 0.5,
  rotation: 1.5707963267948966 rad about [0, 1, 0],
  axis: [1, 0, 0],
  kp: 0.02,
  kd: 0.4,
  torque: 2 Nm,
  control: position,
  limits: [-45 deg, 45 deg],
  color: [1, 1, 0],
}
joint spin from hip { control: velocity, torque: 0.5 N*m, rotation: 0 deg about [1, 0, 0] }

rule make_robot {
  lhs { robot: robot }
  rhs {
    body: base_link
    leg: limb
    body -> leg: socket mirrored
  }
}

rule finish_socket: socket => hip
rule socket_to_spin: socket => spin

rule make_leg {
  lhs {
    leg: limb
    parent -> leg as attach
  }
  rhs {
    leg: long_link { length: 0.25 m }
    parent -> leg as attach
    leg -> toe: spin { offset: 1, mirror: true }
    toe: foot
  }
}

rule wheel_foot: foot => wheel
rule stretch {
  lhs { l: link }
  rhs { l { length: 0.4 m, radius: 0.02 m } }
}
