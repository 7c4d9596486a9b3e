# Sized for a cluster: the paper's grid (75 mm), every position at 9 x 9 x 9 = 729
# orientations (roll, pitch and yaw from -20 to 20 degrees in steps of 5), with every p-norm
# variant of the paper. Run it as a Slurm job array (README, "Running on a cluster"):
#   cablebench estimate experiments/cluster-orientation-sweep.yaml --threads 2 --task-time 00:10:00
#   cablebench slurm experiments/cluster-orientation-sweep.yaml --shards N --time 00:10:00 --cpus-per-task 2
# It is not run in CI, and its results are not committed.
version: 1
name: cluster-orientation-sweep
description: The paper's grid at 729 orientations per position, for a Slurm job array.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
pose_sets:
  - name: tilted
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.075
    convention: colon
    orientations:
      roll: {min: -20, max: 20, step: 5}
      pitch: {min: -20, max: 20, step: 5}
      yaw: {min: -20, max: 20, step: 5}
methods:
  - family: pnorm
    p: [2, 3, 4, 5, 6, 7, 8, 9, 10, 1000, inf]
    constraint: [none, lower]
    reference: [zero, mid]
tolerance: 1.0e-6
