# Every method family of experiments/methods.yaml on the paper's robot and grid (Birglen &
# Gouttefarde: the scaled CoGiRo, 40 kg, tensions in [0, 200] kg, x = -4.6:0.075:4.6,
# y = -1.8:0.075:1.8, z = 0:0.075:2.5, 204,918 poses), so that coverage, mu and time per solve
# of each method are measured where the paper measured its p-norms.
version: 1
name: methods-paper-grid
description: Every method family on the paper's robot and 75 mm grid.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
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
    p: [2, 4, inf]
    constraint: [none, lower, box]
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
