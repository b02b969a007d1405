goal: {position: [10, 0]}
robots:
  - {name: a, position: [0, 0], leader: true}
  - {generate: ring, center: [0, 50], ring_radius: 1e53, count: 3}
