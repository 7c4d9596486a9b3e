# The paper's robot and grid (204,918 poses, 75 mm, MATLAB colon convention) with one method:
# the unconstrained 2-norm, W⁺ w. What `compare` times against p2.py, the same closed form
# vectorized in NumPy over every pose at once.
version: 1
name: p2-only
description: The paper grid with only the unconstrained 2-norm (plus the static test every run has).
robots:
  - id: cogiro-scaled
    file: ../../experiments/robots/cogiro-scaled.yaml
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.075
    convention: colon
methods:
  - family: pnorm
    p: [2]
    constraint: [none]
    reference: [zero]
tolerance: 1.0e-6
