# An alias inside its own anchor: refused at the alias, before yaml-cpp builds a cyclic tree.
name: cycle
stall: &x [*x]
robots:
  - {name: a, position: [1, 1], leader: true}
goal: {position: [5, 5]}
