# The closed-form family on the paper's robot and grid (Birglen & Gouttefarde: the scaled
# CoGiRo, 40 kg, tensions in [0, 200] kg, x = -4.6:0.075:4.6, y = -1.8:0.075:1.8,
# z = 0:0.075:2.5), beside the p-norm variants each one builds on: cf is the unconstrained
# relative 2-norm, puncture starts from the unconstrained absolute 2-norm (W+ w), and the
# barycenter is the redundancy-2 method the paper cites. The report shows how often the improved
# closed form, which never releases a fixed cable, rejects poses of the static workspace.
version: 1
name: closed-form-paper
description: cf, icf and puncture against the 2-norms and the barycenter on the paper's grid.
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
  - family: closed-form
    variant: [cf, icf, puncture]
  - family: pnorm
    p: 2
    reference: [zero, mid]
  - family: barycenter
tolerance: 1.0e-6
