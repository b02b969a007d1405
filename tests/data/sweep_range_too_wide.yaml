base: ../../worlds/paper.yaml
sample: {method: uniform, n: 2, ranges: {controller.beta: [-1e308, 1e308]}}
