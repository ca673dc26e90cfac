# Swept-sphere volumes for Rethink Robotics Baxter (URDF from /work/shared/models/baxter).
# Only the two links whose URDF collision geometry is a mesh that is NOT shipped (`torso`,
# `pedestal`) are listed; every other link keeps its URDF primitives (cylinders, boxes,
# spheres), converted by the loader. Dimensions are ESTIMATES (see README.md): they bound
# Baxter's torso column and pedestal from the URDF's joint origins and public figures.
# Frames: torso = pedestal = base frame (pedestal_fixed and torso_t0 are identity); z up,
# the floor is about 0.93 m below the base frame.
name: baxter
parameters:            # defaults of the paper's experiment; no robot-specific tuning
  d_start: 0.15        # m   (14)
  F_max: 25.0          # N   (15)
  n_p: 25
  zeta: [0.7, 0.7]
  d_geom: 0.005        # m
  d_os: {constant: 0.01, per_speed: 0.02}
  admittance: {stiffness: 100.0, damping_ratio: 1.0}
  cycle_period: 0.001  # s
  gravity: [0, 0, -9.81]
control:
  default: torque      # both 7-DoF arms are torque-capable (joint torque mode of the SDK)
  position:            # the head pan is a position-controlled servo
    - head_pan
volumes:
  # ---- torso (2 volumes, 10 points) ----
  # Main body between the shoulders: box core x -0.09..0.08, y +-0.12, z 0.04..0.42, grown by
  # 0.04 -> x -0.13..0.12, y +-0.16 (the navigator ITB frames sit at y = +-0.156, x = -0.089),
  # z 0.00..0.46 (arm mounts at z = 0.119, y = +-0.22 stay outside: the shoulder links model them).
  - name: torso_body
    link: torso
    radius: 0.04
    points: [[-0.09, -0.12, 0.04], [-0.09, -0.12, 0.42], [-0.09, 0.12, 0.04], [-0.09, 0.12, 0.42], [0.08, -0.12, 0.04], [0.08, -0.12, 0.42], [0.08, 0.12, 0.04], [0.08, 0.12, 0.42]]
  # Column carrying the head pan joint (head_pan at x 0.06, z 0.686).
  - name: torso_column
    link: torso
    radius: 0.07
    points: [[0.0, 0.0, 0.42], [0.04, 0.0, 0.62]]
  # ---- pedestal (2 volumes, 6 points) ----
  # Vertical post from the floor to the torso mount.
  - name: pedestal_column
    link: pedestal
    radius: 0.10
    points: [[0.0, 0.0, -0.82], [0.0, 0.0, -0.06]]
  # Wheeled foot: square +-0.33 m grown by 0.05 m, bottom at the floor (z = -0.93).
  - name: pedestal_foot
    link: pedestal
    radius: 0.05
    points: [[-0.28, -0.28, -0.88], [-0.28, 0.28, -0.88], [0.28, -0.28, -0.88], [0.28, 0.28, -0.88]]
