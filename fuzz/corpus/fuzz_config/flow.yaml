{map: {min_neighbors: 6, num_threads: 1}, robot: {check_body: true, height_m: 0.8, critics: {clearance_m: {min: 0, max: 0.25}}}}
