# The fast exact paths (`solver: auto`) against the general Clarabel path (`solver: general`) on
# the same poses of the paper robot: same admissible percentages and mu, and the cost of each path.
version: 1
name: solver-paths
description: auto vs general solver for a representative subset of the paper's variants.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
pose_sets:
  - name: grid-300mm
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.3
methods:
  - family: pnorm
    p: [2, 3, 1000, inf]
    constraint: [none, lower]
    reference: [zero, mid]
    solver: [auto, general]
discussion: |
  Both paths agree on every variant except p = 1000 on the general path: Clarabel's power cones
  with exponent 1/1000 stop at reduced accuracy ("almost solved") or with a numerical error on
  a few percent of the poses, mostly near the edge of the workspace, and some of those answers
  violate the limits by more than the tolerance, which lowers the general path's percentages.
  The fast path (Newton in the nullspace, started from the infinity-norm solution) converges
  everywhere, and is what `solver: auto` uses; the conformance suite cross-checks both paths.
