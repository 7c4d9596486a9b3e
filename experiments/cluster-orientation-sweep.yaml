# Sized for a cluster: the paper's box at 150 mm, every position at 9 x 9 x 9 = 729
# orientations (roll, pitch and yaw from -20 to 20 degrees in steps of 5), with the standard
# methods. Run it as a Slurm job array (README, "Running on a cluster"):
#   cablebench estimate experiments/cluster-orientation-sweep.yaml --threads 4 --task-time 00:30:00
#   cablebench slurm experiments/cluster-orientation-sweep.yaml --shards N --time 00:30:00 --cpus-per-task 4
# It is not run in CI, and its results are not committed.
version: 1
name: cluster-orientation-sweep
description: The paper robot's box at 150 mm, 729 orientations per position, for a Slurm job array.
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
      roll: {min: -20, max: 20, step: 5}
      pitch: {min: -20, max: 20, step: 5}
      yaw: {min: -20, max: 20, step: 5}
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
