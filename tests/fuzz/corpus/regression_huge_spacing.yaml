goal: {position: [10, 0]}
robots:
  - {name: a, position: [0, 0], leader: true}
  - {generate: grid, origin: [1, 1], rows: 2, cols: 2, spacing: 1e30}
