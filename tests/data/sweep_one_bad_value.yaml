base: ../../worlds/paper.yaml
vary:
  controller.beta: [1, -2]
