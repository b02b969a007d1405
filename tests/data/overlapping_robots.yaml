goal: {position: [5, 5]}
robots:
  - {name: a, position: [1, 1], leader: true}
  - {name: b, position: [1, 1]}
