# The paper's robot (Birglen & Gouttefarde, Tables 1-2) with a swivel pulley at every anchor.
# Not a surveyed machine: an illustration of what pulleys change. The radius is that of
# CoGiRo's pulleys (100 mm, as the CoGiRo publications state for the full-size robot); the
# cables are taken to run up the frame's posts to the pulleys (swivel axes vertical, the cable
# travelling up, +z, into each pulley), so each anchor G_i is where its cable meets its pulley.
version: 1
name: scaled CoGiRo with 100 mm swivel pulleys
source: >-
  L. Birglen and M. Gouttefarde, "Comparison of redundancy resolution methods for a cable-suspended spatial parallel robot": Tables 1-2 and Eq. (12); the 100 mm pulley radius as the CoGiRo publications state for the full-size robot; the pulley axes are this project's choice (an illustration, not a surveyed machine).
description: >
  Tables 1-2 (metres) and Eq. (12), forces in kilogram-force, with a swivel pulley of radius
  0.1 m at each anchor, axis +z (cables up the posts).
anchors:            # G_1 .. G_8, world frame (Table 1): where the cables meet the pulleys
  - [-4.20, -1.80, 3.00]
  - [-4.60, -1.35, 3.00]
  - [-4.60,  1.35, 3.00]
  - [-4.20,  1.80, 3.00]
  - [ 4.20,  1.80, 3.00]
  - [ 4.60,  1.35, 3.00]
  - [ 4.60, -1.35, 3.00]
  - [ 4.20, -1.80, 3.00]
attachments:        # M_1 .. M_8, platform frame (Table 2)
  - [ 0.25, -0.25, 0.00]
  - [-0.25,  0.17, 0.50]
  - [-0.25, -0.13, 0.00]
  - [ 0.25,  0.17, 0.50]
  - [-0.25,  0.25, 0.00]
  - [ 0.25, -0.17, 0.50]
  - [ 0.25,  0.13, 0.00]
  - [-0.25, -0.17, 0.50]
mass: 40
center_of_mass: [0, 0, 0]
tension_min: 0
tension_max: 200
gravity: [0, 0, -1]
pulleys: {radius: 0.1, axis: [0, 0, 1]}
