# A config using every value kind the readers know.
name: quick
seed: 7
camera: {width: 320, height: 240, fx: 285.6, fy: 285.6}
distance_m: [2.0, 4.5]
renderer: embree
enabled: true
objects:
  - {mesh: "box.ply", scale: 0.001}
  - mesh: sphere.obj
    count: 3
