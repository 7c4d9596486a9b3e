# End-to-end workload of the performance gate (.ci/perf-gate): a whole `run` that exercises
# what run-paper-pnorm.yaml cannot (it must stay readable by old commits): the closed forms,
# the barycenter, Dykstra, every workspace family, a hull by ray bisection, a trajectory with
# its dynamic wrench and continuity, on the paper's robot with a body and an obstacle. Small
# enough that callgrind counts it in under a minute.
version: 1
name: run-mixed
description: Gate workload, every kind of family and pose set end to end on the paper's robot.
robots:
  - id: cogiro-scaled
    file: ../../experiments/robots/cogiro-scaled.yaml
    inertia: {diagonal: [1.7333, 1.7333, 2.4]}
    platform_body:
      - [0.25, -0.25, 0.00]
      - [-0.25, 0.17, 0.50]
      - [-0.25, -0.13, 0.00]
      - [0.25, 0.17, 0.50]
      - [-0.25, 0.25, 0.00]
      - [0.25, -0.17, 0.50]
      - [0.25, 0.13, 0.00]
      - [-0.25, -0.17, 0.50]
    obstacles:
      - {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 1.0]}
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.45
    convention: colon
  - name: hull
    kind: hull
    within: grid
    center: [0, 0, 1.25]
    subdivisions: 1
    depth: 4
  - name: crossing
    kind: line
    from: [-1.75, -1.7, 1.3]
    to: [-1.75, 1.7, 1.3]
    duration: 1
    interpolation: quintic
    rate: [100]
methods:
  - family: pnorm
    p: [2, inf]
    constraint: [none, lower]
    reference: [mid]
  - family: closed-form
    variant: [cf, icf, puncture]
  - family: barycenter
    variant: [vertex-mean]
  - family: dykstra
  - family: optimally-safe
  - family: wrench-feasible
  - family: capacity-margin
  - family: wrench-closure
  - family: interference-free
    clearance: [0.01]
  - family: dynamic-feasible
    acceleration: [[1, 1, 1, 0, 0, 0]]
tolerance: 1.0e-6
