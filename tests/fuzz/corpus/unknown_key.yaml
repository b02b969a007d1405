# A misspelt controller key: the error must point at line 7, column 3.
name: typo
goal: {position: [10, 0]}
controller:
  beta: 1.0
  rho0: 2.0
  alpah: 0.1
robots:
  - {name: leader, position: [0, 0], leader: true}
