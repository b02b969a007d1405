base: ../../worlds/paper.yaml
vary:
  stall: &x [*x]
