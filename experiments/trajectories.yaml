# Tension continuity along trajectories of the paper's robot: every p-norm variant of the paper,
# the barycenter, the closed forms and the other standard methods, solved sample by sample at two
# rates, with the dynamic (Newton–Euler) wrench of the motion.
#
# The paper gives no inertia for the platform; this experiment assumes its 40 kg as a uniform
# box of 0.6 × 0.6 × 0.4 m about its centre of mass (I = m (b² + c²) / 12 about each axis).
#
# `crossing` (x = -1.75 m, z = 1.3 m) and `high-crossing` (x = -3.5 m, z = 2.3 m) run across the
# box along y, where a scan of lines through the box at 500 samples/s showed the relative
# ∞-norm solution switching near y = ±1.6 m; `tour` is a waypoint path through the box with a
# yaw turn; `loop` a horizontal circle. Which methods jump is the report's to say, from the
# numbers.
version: 1
name: trajectories
description: Tension continuity along trajectories of the scaled CoGiRo, at two rates, with the dynamic wrench.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
    inertia: {diagonal: [1.7333, 1.7333, 2.4]}
pose_sets:
  - name: crossing
    kind: line
    from: [-1.75, -1.7, 1.3]
    to: [-1.75, 1.7, 1.3]
    duration: 4
    interpolation: quintic
    rate: [250, 500]
  - name: high-crossing
    kind: line
    from: [-3.5, -1.7, 2.3]
    to: [-3.5, 1.7, 2.3]
    duration: 4
    interpolation: quintic
    rate: [250, 500]
  - name: tour
    kind: trajectory
    interpolation: quintic
    rate: [250, 500]
    waypoints:
      - {t: 0.0, position: [-3.5, 0.0, 1.0]}
      - {t: 4.0, position: [3.5, 0.5, 1.5], rpy_deg: [0, 0, 10]}
      - {t: 6.0, position: [3.5, -1.0, 0.5]}
  - name: loop
    kind: circle
    center: [0.0, 0.0, 1.25]
    radius: 1.2
    period: 6
    rate: [250, 500]
methods:
  - family: pnorm
    p: [2, 3, 4, 5, 6, 7, 8, 9, 10, 1000, inf]
    constraint: [none, lower]
    reference: [zero, mid]
  - family: barycenter
    variant: [centroid, vertex-mean]
  - family: closed-form
    variant: [cf, icf, puncture]
  - family: optimally-safe
  - family: analytic-centre
  - family: dykstra
    reference: mid
tolerance: 1.0e-6
