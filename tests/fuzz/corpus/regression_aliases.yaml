goal: {position: [10, 0]}
robots:
  - {name: a, position: [0, 0], leader: true}
  - &big {generate: grid, name: g, origin: [-900, -900], rows: 1000, cols: 900, spacing: 2}
  - *big
  - *big
