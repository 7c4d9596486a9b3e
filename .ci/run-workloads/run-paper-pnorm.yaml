# End-to-end workload of the performance gate (.ci/perf-gate): a whole `run` of the paper's
# robot and all 44 p-norm variants on the paper's box at a 0.3 m step (3,627 poses) and one
# z slice, every file a run writes (poses, summary, profile, histograms, manifest). Only
# features that every commit since the gate's first end-to-end history point reads, so
# .ci/perf-history can measure it at old commits too: do not add newer fields here (they go in
# run-mixed.yaml).
version: 1
name: run-paper-pnorm
description: Gate workload, the paper's p-norm variants end to end on a coarse box.
robots:
  - id: cogiro-scaled
    file: ../../experiments/robots/cogiro-scaled.yaml
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.3
    convention: colon
  - name: slice-z1.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 1.25
    step: 0.3
methods:
  - family: pnorm
    p: [2, 3, 4, 5, 6, 7, 8, 9, 10, 1000, inf]
    constraint: [none, lower]
    reference: [zero, mid]
tolerance: 1.0e-6
