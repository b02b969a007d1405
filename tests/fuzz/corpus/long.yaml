# Runs for hours (1e7 steps), for the interrupt test: it is stopped long before the end.
name: long
time: {dt: 0.01, duration: 100000}
goal: {position: [10, 0]}
robots:
  - {name: leader, position: [0, 0], leader: true}
  - {name: f1, position: [0, 3]}
