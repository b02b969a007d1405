base: ../../worlds/paper.yaml
vary:
  seed: [5, 6, 7]
trials: 2
