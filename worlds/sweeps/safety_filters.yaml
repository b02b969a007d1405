# The three safety filters on a wedge whose followers start at random places, the law's
# repulsion off (safety_team.yaml), ten seeds each: the same ten seeds for every filter, so
# the runs pair up. About 10 s on 2 cores:
#   formation sweep worlds/sweeps/safety_filters.yaml --out out/filters
#   formation sweep --table md out/filters --metrics collision_free,contacts,time_to_goal,control_effort
#   formation sweep --compare safety.type=none,orca out/filters
#   formation sweep --figure out/filters/runs.csv --x safety.type --y success -o filters.png
base: safety_team.yaml
vary:
  safety.type: [none, cbf, orca]
trials: 10
keep: [summary]
