# Every registered method family on three robots: the paper's scaled CoGiRo (8 cables,
# redundancy 2), the same without cable 8 (7 cables, redundancy 1) and with four lower cables
# (12 cables, redundancy 6, fully constrained). A method that applies to only some robots (a
# p-norm with one weight per cable of the 8-cable robot) runs on those; its rows elsewhere are
# `unsupported` and the report leaves it out of that robot's section.
version: 1
name: methods
description: Every method family, compared on three robots of different redundancy.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
  - id: cogiro-scaled-7
    file: robots/cogiro-scaled-7.yaml
  - id: cogiro-scaled-12
    file: robots/cogiro-scaled-12.yaml
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.15
    convention: colon
  - name: slice-z1.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 1.25
    step: 0.1
methods:
  - family: pnorm
    p: [2, 4, inf]
    constraint: [none, lower]
    reference: [zero, mid]
  # Per-cable weights, min ||D (f - f_mid)||_p: the four cables attached at the top of the
  # platform (2, 4, 6, 8) count twice, pulling their tensions nearer mid-range.
  - family: pnorm
    p: [2, 4]
    constraint: box
    reference: mid
    weights: [1, 2, 1, 2, 1, 2, 1, 2]
  - family: barycenter
    variant: [centroid, vertex-mean]
  - family: closed-form
    variant: [cf, icf, puncture]
  - family: optimally-safe
    alpha: [0, 1, 2]
  - family: analytic-centre
  - family: dykstra
    reference: [zero, mid]
  - family: alternating-projection
    reference: mid
tolerance: 1.0e-6
