# What swivel pulleys change: the paper's robot with fixed exit points and with 100 mm swivel
# pulleys at its anchors, on the paper's box at the paper's 75 mm step, with the p-norm
# variants the paper compares most (p = 2 and p = ∞, unconstrained and f ≥ f_min, absolute and
# relative). Poses where a platform point would be outside the pulley model's domain are
# `invalid-pose` rows.
version: 1
name: pulleys
description: The paper robot with and without swivel pulleys (radius 0.1 m, vertical axes).
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
  - id: cogiro-scaled-pulleys
    file: robots/cogiro-scaled-pulleys.yaml
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.075
    convention: colon
  - name: slice-z1.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 1.25
    step: 0.05
methods:
  - family: pnorm
    p: [2, inf]
    constraint: [none, lower]
    reference: [zero, mid]
