map:
  sampling_voxel_m: 0.2
  neighbor_radius_m: 0.6
  plane_fit: pca
  preprocess:
    voxel_leaf_m: 0.05
robot:
  motion_model: dubins
  turning_radius_m: 2.5
  critics:
    tilt_deg:
      max: 25
planner:
  planner: RRTstar
