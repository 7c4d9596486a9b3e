# The robot of Birglen & Gouttefarde, "Comparison of redundancy resolution methods for a
# cable-suspended spatial parallel robot": a scaled-down CoGiRo with 8 cables.
version: 1
name: scaled CoGiRo (Birglen & Gouttefarde)
source: >-
  L. Birglen and M. Gouttefarde, "Comparison of redundancy resolution methods for a cable-suspended spatial parallel robot": Table 1 (anchors G_i), Table 2 (attachments M_i), Eq. (12) (40 kg platform, tensions in [0, 200] kg).
description: >
  Tables 1-2 (metres) and Eq. (12). Forces in kilogram-force: gravity [0, 0, -1] and a
  40 kg platform give the required wrench w = [0, 0, 40, 0, 0, 0] of Eq. (11).
anchors:            # G_1 .. G_8, world frame (Table 1)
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
