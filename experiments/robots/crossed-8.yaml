# A fully constrained 8-cable robot (not a published design; for the wrench-closure workspace,
# which is empty for a suspended robot): anchors at the top and bottom corners of a 10 x 4.4 x 3 m
# frame around the paper's Cartesian box, each top cable attached to the lower face of a 0.4 m
# platform and each bottom cable to its upper face, the attachment points turned by +30 degrees
# (top cables) and -30 degrees (bottom cables) about z. Units as the paper's robot: metres and
# kilogram-force.
version: 1
name: crossed 8-cable frame (fully constrained, test design)
source: >-
  This project's test design (not a published machine): a fully constrained frame around the Cartesian box of Birglen and Gouttefarde's paper, for the wrench-closure workspace.
description: Fully constrained test robot; anchors at the corners of a 10 x 4.4 x 3 m frame, crossed attachments on a 0.4 m platform.
anchors:
  - [5, 2.2, 3]
  - [-5, 2.2, 3]
  - [-5, -2.2, 3]
  - [5, -2.2, 3]
  - [5, 2.2, 0]
  - [-5, 2.2, 0]
  - [-5, -2.2, 0]
  - [5, -2.2, 0]
attachments:
  - [0.0732, 0.2732, -0.1]
  - [-0.2732, 0.0732, -0.1]
  - [-0.0732, -0.2732, -0.1]
  - [0.2732, -0.0732, -0.1]
  - [0.2732, 0.0732, 0.1]
  - [-0.0732, 0.2732, 0.1]
  - [-0.2732, -0.0732, 0.1]
  - [0.0732, -0.2732, 0.1]
mass: 40
tension_min: 0
tension_max: 200
