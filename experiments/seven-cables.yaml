# A second robot, a subset of methods: the scaled CoGiRo with cable 8 removed (redundancy 1).
# Shows that any variant added to an experiment appears in every table and chart of the report.
# The sign-constrained finite-p variants run on the general (Clarabel) path here, since the
# polygon fast path needs redundancy 2.
version: 1
name: seven-cables
description: Redundancy 1 instead of 2; p = 2, 4, inf; absolute and relative; with and without f >= 0.
robots:
  - id: cogiro-scaled-7
    file: robots/cogiro-scaled-7.yaml
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.1
  - name: slice-z1.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 1.25
    step: 0.05
methods:
  - family: pnorm
    p: [2, 4, inf]
    constraint: [none, lower]
    reference: [zero, mid]
