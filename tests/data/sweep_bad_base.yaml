base: overlapping_robots.yaml
vary: {}
