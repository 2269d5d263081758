rg 1
grammar g
start s
node s
terminal node link
terminal edge joint

link a { length: 0.1, radius: 2 deg, density: 3 kg, friction: 0.5 m }
link b { shape: sphere, base: yes, color: [1, 0], length: [1 m, 2 m] }
joint c { type: hing, rotation: 90 about [0, 1, 0], axis: [0, 0, 0], limits: [30 deg, -30 deg] }
joint d { rotation: [0, 1, 0], torque: 1 kg/m, control: fast, kp: -1, mirror: true }
link e { radius: 0 m, length: -1 m, color: [2, 0, 0] }

rule r: s => link
