goal: {position: [10, 0]}
formation: {shape: offsets, offsets: {f1: [-1, 2]}}
stall: {escape: virtual_obstacle}
controller: {type: leader_follower, leader_feedback: 1}
robots:
  - {name: a, position: [0, 0], leader: true}
  - {name: f1, position: [-2, 2]}
expect: {formed_within: 5, stalled: false}
