# A total-orientation study of the paper's robot: the paper's box at 300 mm, every position at
# 27 orientations (roll and pitch -10, 0, 10 degrees, yaw -15, 0, 15 degrees). The report gives,
# per method, the positions admissible at every orientation (the total-orientation workspace) and
# at some orientation, beside the share of all position x orientation poses.
version: 1
name: orientation-sweep
description: The paper robot's box at 27 orientations per position.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
pose_sets:
  - name: tilted
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.3
    convention: colon
    orientations:
      roll: {min: -10, max: 10, step: 10}
      pitch: {min: -10, max: 10, step: 10}
      yaw: {min: -15, max: 15, step: 15}
methods:
  - family: pnorm
    p: [2, inf]
    constraint: [none, lower]
    reference: mid
  - family: barycenter
  - family: closed-form
    variant: icf
  - family: optimally-safe
tolerance: 1.0e-6
