robot: &r
  length_m: 1.2
  width_m: 0.7
# comment
planner:
  planner: 'PRM*'
  time_s: 2.5
