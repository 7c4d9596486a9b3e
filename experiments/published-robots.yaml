# Every method family on every shipped robot: the paper's scaled CoGiRo and eight machines
# whose geometry is published (robot files in robots/, each with its source). Each robot is
# solved on its own box, the bounding box of its anchors (from the floor up for a suspended
# robot), 20 x 20 x 16 poses at one orientation, and gets its own required wrench set for the
# workspace analyses that test one: 10 % of the platform's weight in each force direction and
# 1 % of it (per metre) in each moment, in the robot's force unit. The grid is sized so that the
# whole run takes about a minute on two cores (`cablebench estimate` says how long here).
# The interference-free workspace checks the cables against each other on every robot (no
# robot file gives a platform body or obstacles; experiments/workspaces.yaml adds them). The
# dynamic-feasible workspace needs the platform's inertia, which only CoGiRo's file gives: its
# rows are `unsupported` on the other robots.
version: 1
name: published-robots
description: Every method family on the paper's robot and on eight published cable robots, each on the box of its own frame.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
    pose_sets: [box-cogiro-scaled]
    wrench_set:
      kind: box
      half_widths: [4, 4, 4, 0.4, 0.4, 0.4]
  - id: cogiro
    file: robots/cogiro.yaml
    pose_sets: [box-cogiro]
    wrench_set:
      kind: box
      half_widths: [89.33, 89.33, 89.33, 8.933, 8.933, 8.933]
  - id: ipanema-1
    file: robots/ipanema-1.yaml
    pose_sets: [box-ipanema-1]
    wrench_set:
      kind: box
      half_widths: [24.53, 24.53, 24.53, 2.453, 2.453, 2.453]
  - id: ipanema-2
    file: robots/ipanema-2.yaml
    pose_sets: [box-ipanema-2]
    wrench_set:
      kind: box
      half_widths: [9.81, 9.81, 9.81, 0.981, 0.981, 0.981]
  - id: caroca-pulleys
    file: robots/caroca-pulleys.yaml
    pose_sets: [box-caroca-pulleys]
    wrench_set:
      kind: box
      half_widths: [29.43, 29.43, 29.43, 2.943, 2.943, 2.943]
  - id: segesta
    file: robots/segesta.yaml
    pose_sets: [box-segesta]
    wrench_set:
      kind: box
      half_widths: [0.1226, 0.1226, 0.1226, 0.01226, 0.01226, 0.01226]
  - id: acrobot
    file: robots/acrobot.yaml
    pose_sets: [box-acrobot]
    wrench_set:
      kind: box
      half_widths: [0.981, 0.981, 0.981, 0.0981, 0.0981, 0.0981]
  - id: cable-robot-simulator
    file: robots/cable-robot-simulator.yaml
    pose_sets: [box-cable-robot-simulator]
    wrench_set:
      kind: box
      half_widths: [98.1, 98.1, 98.1, 9.81, 9.81, 9.81]
  - id: nist-robocrane
    file: robots/nist-robocrane.yaml
    pose_sets: [box-nist-robocrane]
    wrench_set:
      kind: box
      half_widths: [0.981, 0.981, 0.981, 0.0981, 0.0981, 0.0981]
pose_sets:
  - name: box-cogiro-scaled
    kind: box
    x: {min: -4.6, max: 4.6, count: 20}
    y: {min: -1.8, max: 1.8, count: 20}
    z: {min: 0.0, max: 2.5, count: 16}
    convention: linspace
  - name: box-cogiro
    kind: box
    x: {min: -7.52, max: 7.52, count: 20}
    y: {min: -5.53, max: 5.48, count: 20}
    z: {min: 0.0, max: 5.42, count: 16}
    convention: linspace
  - name: box-ipanema-1
    kind: box
    x: {min: -2.0, max: 2.0, count: 20}
    y: {min: -1.5, max: 1.5, count: 20}
    z: {min: 0.0, max: 2.0, count: 16}
    convention: linspace
  - name: box-ipanema-2
    kind: box
    x: {min: -4.0, max: 4.0, count: 20}
    y: {min: -3.0, max: 3.0, count: 20}
    z: {min: 1.0, max: 5.0, count: 16}
    convention: linspace
  - name: box-caroca-pulleys
    kind: box
    x: {min: -1.659, max: 1.659, count: 20}
    y: {min: -3.159, max: 3.159, count: 20}
    z: {min: 0.0, max: 3.221, count: 16}
    convention: linspace
  - name: box-segesta
    kind: box
    x: {min: -0.74, max: 0.74, count: 20}
    y: {min: -0.679, max: 0.679, count: 20}
    z: {min: 0.0, max: 1.007, count: 16}
    convention: linspace
  - name: box-acrobot
    kind: box
    x: {min: 0.045, max: 1.09, count: 20}
    y: {min: 0.04, max: 1.095, count: 20}
    z: {min: 0.0, max: 1.165, count: 16}
    convention: linspace
  - name: box-cable-robot-simulator
    kind: box
    x: {min: 0.42, max: 11.3, count: 20}
    y: {min: 0.5, max: 14.9, count: 20}
    z: {min: 0.6, max: 8.0, count: 16}
    convention: linspace
  - name: box-nist-robocrane
    kind: box
    x: {min: -3.0, max: 3.0, count: 20}
    y: {min: -1.7321, max: 3.4642, count: 20}
    z: {min: 0.0, max: 3.0, count: 16}
    convention: linspace
methods:
  - family: pnorm
    p: [2, inf]
    constraint: [none, lower]
    reference: [zero, mid]
  - family: barycenter
    variant: [centroid, vertex-mean]
  - family: closed-form
    variant: [cf, icf, puncture]
  - family: optimally-safe
    alpha: [0, 1]
  - family: analytic-centre
  - family: dykstra
    reference: mid
  - family: alternating-projection
    reference: mid
  - family: wrench-feasible
  - family: capacity-margin
  - family: wrench-closure
  - family: interference-free
  - family: dynamic-feasible
    acceleration: [1, 1, 1, 0.5, 0.5, 0.5]
tolerance: 1.0e-6
# One bit per pose and method (the admissibility file) instead of every row: the report's
# 3-D static workspaces come from it, and the summary holds every statistic.
outputs:
  per_pose: none
  admissibility: true
