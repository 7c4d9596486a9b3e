# Methods from outside cablebench beside the built-in ones, on the paper's robot and grid
# (Birglen & Gouttefarde: the scaled CoGiRo, 40 kg, tensions in [0, 200] kg, 75 mm grid,
# 204,918 poses): three plugins speaking plugins/PROTOCOL.md, each computing the unconstrained
# 2-norm f = W^T (W W^T)^-1 w that the built-in pnorm p = 2 computes, so that their answers
# can be held to the built-in one pose by pose, and the protocol's overhead (the overhead_ns
# output) read beside each method's own time.
#
# Run `bash plugins/setup` first (it builds the C plugin and a NumPy virtual environment
# under target/plugins), then `cablebench run experiments/external-methods.yaml` from the
# repository's root (`just external-methods` does both).
version: 1
name: external-methods
description: Plugins in Python (NumPy, pure Python) and C beside the built-in 2-norm.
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
methods:
  - family: pnorm
    p: 2
    constraint: none
    reference: zero
  - family: closed-form
    variant: cf
  # NumPy, the whole batch of 4096 poses at once (its time per pose is the batch's divided
  # evenly).
  - family: external
    name: numpy-p2
    command: target/plugins/venv/bin/python plugins/python/numpy_p2.py
  # C, pose by pose, no helper.
  - family: external
    name: c-p2
    command: target/plugins/p2-c
  # Pure Python, pose by pose, through the helper.
  - family: external
    name: stdlib-p2
    command: python3 plugins/python/p2_stdlib.py
tolerance: 1.0e-6
