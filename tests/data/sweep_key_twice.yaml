base: ../../worlds/paper.yaml
vary:
  controller.beta: [1, 2]
  controller.beta: [3]
