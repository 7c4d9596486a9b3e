# The wrench-feasible workspace of the paper's robot: where the platform holds its 40 kg payload
# and also resists any external wrench of the box ±5 kg of force on each axis and ±1 kg·m of
# moment about each axis (64 vertices, each an exact feasibility test), beside the static
# workspace of the payload alone, on the paper's grid; and the capacity margin of that box (how
# far, in wrench units, it could move before leaving the available wrench set). Beside it, the
# wrench-closure workspace (where positive tensions balance any wrench): empty for the suspended
# paper robot, as it must be, and measured on a fully constrained 8-cable frame around the same
# box (robots/crossed-8.yaml, a test design).
version: 1
name: wrench-workspaces
description: Wrench-feasible workspace of the scaled CoGiRo for a box of disturbances, beside its static workspace; wrench-closure workspaces of it and of a fully constrained frame.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
  - id: crossed-8
    file: robots/crossed-8.yaml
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
wrench_set:
  kind: box
  half_widths: [5, 5, 5, 1, 1, 1]
methods:
  - family: wrench-feasible
  - family: capacity-margin
  - family: wrench-closure
  - family: optimally-safe
tolerance: 1.0e-6
