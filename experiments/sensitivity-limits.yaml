# The second half of the discrepancy study: the paper's grid, with the tension limits and the
# payload perturbed, to see which modelling choice could move W_S from 74.25 % to 71.9 %.
version: 1
name: sensitivity-limits
description: W_S and the 2-norm percentage on the paper's grid under perturbed limits and payload.
robots:
  - {id: paper-limits, file: robots/cogiro-scaled.yaml}
  - {id: fmin-0.2kg, file: robots/cogiro-scaled.yaml, tension_min: 0.2}
  - {id: fmin-0.3kg, file: robots/cogiro-scaled.yaml, tension_min: 0.3}
  - {id: fmin-0.4kg, file: robots/cogiro-scaled.yaml, tension_min: 0.4}
  - {id: fmin-0.5kg, file: robots/cogiro-scaled.yaml, tension_min: 0.5}
  - {id: fmin-1kg, file: robots/cogiro-scaled.yaml, tension_min: 1}
  - {id: fmin-2kg, file: robots/cogiro-scaled.yaml, tension_min: 2}
  - {id: fmax-190kg, file: robots/cogiro-scaled.yaml, tension_max: 190}
  - {id: mass-42kg, file: robots/cogiro-scaled.yaml, mass: 42}
pose_sets:
  - {name: grid, kind: box, x: {min: -4.6, max: 4.6}, y: {min: -1.8, max: 1.8}, z: {min: 0.0, max: 2.5}, step: 0.075, convention: colon}
methods:
  - {family: pnorm, p: 2}
