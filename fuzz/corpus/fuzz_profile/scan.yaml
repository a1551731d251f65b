robot: builtin:robots/s4y.robi
scan: {topic: scan, sector_deg: 10}
topics: {camera: ""}
calibration: {max_accel: 0.8, motor_lag: 0.05}
