# A reduced total-orientation sweep that fits one machine's disk by keeping the workspace, not
# the tensions: the paper's box at 150 mm, every position at 5 x 5 x 5 = 125 orientations (roll
# and pitch from -10 to 10 degrees in steps of 5, yaw from -20 to 20 in steps of 10), with every
# p-norm variant of the paper. Its `outputs:` block keeps no per-pose rows but the compact
# admissibility file (one bit per pose x method) and the streaming aggregates (summary with mu
# quantiles, profile by height). `cablebench estimate` prints the size of each output choice;
# the report's "Orientation workspaces" and profile tables come from the compact file and the
# profile alone. Disk budget: 100 MB for the per-pose file (every row would take gigabytes).
version: 1
name: orientation-sweep-compact
description: The paper's box at 150 mm and 125 orientations per position, compact outputs.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
pose_sets:
  - name: tilted
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.15
    convention: colon
    orientations:
      roll: {min: -10, max: 10, step: 5}
      pitch: {min: -10, max: 10, step: 5}
      yaw: {min: -20, max: 20, step: 10}
methods:
  - family: pnorm
    p: [2, 3, 4, 5, 6, 7, 8, 9, 10, 1000, inf]
    constraint: [none, lower]
    reference: [zero, mid]
tolerance: 1.0e-6
outputs:
  per_pose: none
  admissibility: true
