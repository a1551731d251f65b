# Navigation settings for learning in the simulator (`mbl learn --sim`, tables/learning.mbt).
# Keys as in tables/navigation.yaml; the rest keep their defaults.
max_move_m: 1.45             # LEARN goals reach out to (nearly) the grid's 1.5 m horizon ...
min_move_m: 0.1              # ... from this close
point_tolerance_m: 0.06      # = the learner's reach: arriving ends the episode
stuck_time_s: 1000000        # learning never counts as stuck
