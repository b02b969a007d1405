# The paper's controller against its inter-robot repulsion beta, over 20 random
# obstacle fields per value: success (no contact, goal within 120 s), time to goal and
# clearances, with 95 % intervals. About 1 s on 2 cores:
#   formation sweep worlds/sweeps/paper_beta.yaml --out out/beta
base: random_field.yaml
vary:
  controller.beta: [0.25, 0.5, 1, 2, 4]
trials: 20
keep: [summary]
