# Why is our static workspace 74.25 % of the box and the paper's 71.9 %? This experiment varies
# how the Cartesian box C of Eq. (13) is discretized, on the paper's robot, and reports W_S and
# the unconstrained 2-norm percentage for each variant.
version: 1
name: sensitivity-grid
description: W_S and the 2-norm percentage under other discretizations of the paper's box.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
pose_sets:
  - {name: colon-75mm, kind: box, x: {min: -4.6, max: 4.6}, y: {min: -1.8, max: 1.8}, z: {min: 0.0, max: 2.5}, step: 0.075, convention: colon}
  - {name: open-75mm, kind: box, x: {min: -4.6, max: 4.6}, y: {min: -1.8, max: 1.8}, z: {min: 0.0, max: 2.5}, step: 0.075, convention: open}
  - {name: centered-75mm, kind: box, x: {min: -4.6, max: 4.6}, y: {min: -1.8, max: 1.8}, z: {min: 0.0, max: 2.5}, step: 0.075, convention: centered}
  - {name: linspace-123x49x34, kind: box, x: {min: -4.6, max: 4.6, count: 123}, y: {min: -1.8, max: 1.8, count: 49}, z: {min: 0.0, max: 2.5, count: 34}, convention: linspace}
  - {name: colon-50mm, kind: box, x: {min: -4.6, max: 4.6}, y: {min: -1.8, max: 1.8}, z: {min: 0.0, max: 2.5}, step: 0.05, convention: colon}
  - {name: colon-100mm, kind: box, x: {min: -4.6, max: 4.6}, y: {min: -1.8, max: 1.8}, z: {min: 0.0, max: 2.5}, step: 0.1, convention: colon}
methods:
  - {family: pnorm, p: 2}
