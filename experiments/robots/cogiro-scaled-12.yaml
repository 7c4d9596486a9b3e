# A fully constrained 12-cable variant of the scaled CoGiRo (Birglen & Gouttefarde, Tables 1-2):
# its 8 upper cables plus 4 cables from floor anchors at the corners of the box to the lower
# corners of the platform, so the platform can be pulled down as well as up (redundancy 6).
version: 1
name: scaled CoGiRo with 4 lower cables
source: >-
  L. Birglen and M. Gouttefarde, "Comparison of redundancy resolution methods for a cable-suspended spatial parallel robot": Tables 1-2 and Eq. (12) for the eight upper cables; the four lower cables are this project's design (not a published machine).
description: >
  Upper anchors and attachments as in Tables 1-2 (metres); lower anchors at the floor corners of
  the Cartesian box, attached to the corners of the platform's lower face. Forces in
  kilogram-force: gravity [0, 0, -1], a 40 kg platform, tensions in [0, 200] kg.
anchors:            # G_1 .. G_8 (Table 1), then the four floor anchors
  - [-4.20, -1.80, 3.00]
  - [-4.60, -1.35, 3.00]
  - [-4.60,  1.35, 3.00]
  - [-4.20,  1.80, 3.00]
  - [ 4.20,  1.80, 3.00]
  - [ 4.60,  1.35, 3.00]
  - [ 4.60, -1.35, 3.00]
  - [ 4.20, -1.80, 3.00]
  - [-4.60, -1.80, 0.00]
  - [-4.60,  1.80, 0.00]
  - [ 4.60,  1.80, 0.00]
  - [ 4.60, -1.80, 0.00]
attachments:        # M_1 .. M_8 (Table 2), then the lower corners of the platform
  - [ 0.25, -0.25, 0.00]
  - [-0.25,  0.17, 0.50]
  - [-0.25, -0.13, 0.00]
  - [ 0.25,  0.17, 0.50]
  - [-0.25,  0.25, 0.00]
  - [ 0.25, -0.17, 0.50]
  - [ 0.25,  0.13, 0.00]
  - [-0.25, -0.17, 0.50]
  - [-0.25, -0.25, 0.00]
  - [-0.25,  0.25, 0.00]
  - [ 0.25,  0.25, 0.00]
  - [ 0.25, -0.25, 0.00]
mass: 40
center_of_mass: [0, 0, 0]
tension_min: 0
tension_max: 200
gravity: [0, 0, -1]
