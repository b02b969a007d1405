base: ../../worlds/paper.yaml
vary:
  robots.0.mass: [1, 2]
  robots.leader.mass: [3]
