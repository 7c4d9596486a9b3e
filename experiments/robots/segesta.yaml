# SEGESTA (University of Duisburg-Essen), a ten-cable fully constrained robot, as CASPR
# models it. Transcribed value for value; metres, kilograms, newtons, gravity 9.81 m/s^2
# along -z. CASPR gives every cable force_max 5000 N and the end effector 0.125 kg: they are
# transcribed as they are; the machine's own winch limits are not in the source.
# Derived figures: the source file states none.
version: 1
name: SEGESTA (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/SEGESTA/SEGESTA_cables.xml (cable set
  "original", force_min 0 N, force_max 5000 N) and SEGESTA_bodies.xml (mass 0.125 kg, centre of
  mass at the origin). Machine: C. Reichert, T. Bruckmann, "Unified contact force control
  approach for cable-driven parallel robots using an impedance/admittance control strategy",
  Proc. 14th IFToMM World Congress, 2015, pp. 645-654.
description: >
  Ten cables, fully constrained, a 1.5 m frame; forces in newtons.
anchors:            # CASPR cables 1..10, m
  - [ 0.7400, -0.6790, 0.0000]
  - [-0.7340, -0.6425, 0.0975]
  - [ 0.7400, -0.6790, 1.0070]
  - [-0.7400, -0.6790, 1.0070]
  - [ 0.7340,  0.6425, 0.0975]
  - [-0.7400,  0.6790, 0.0000]
  - [ 0.7400,  0.6790, 1.0070]
  - [-0.7400,  0.6790, 1.0070]
  - [-0.0090, -0.6320, 0.8110]
  - [ 0.0090,  0.6320, 0.8110]
attachments:        # m
  - [ 0.0400,  0.0000,  0.0350]
  - [-0.0400,  0.0000,  0.0350]
  - [ 0.0375, -0.0375, -0.0350]
  - [-0.0375, -0.0375, -0.0350]
  - [ 0.0400,  0.0000,  0.0350]
  - [-0.0400,  0.0000,  0.0350]
  - [ 0.0375,  0.0375, -0.0350]
  - [-0.0375,  0.0375, -0.0350]
  - [ 0.0000, -0.0450,  0.0385]
  - [ 0.0000,  0.0450,  0.0385]
mass: 0.125
center_of_mass: [0, 0, 0]
tension_min: 0
tension_max: 5000
gravity: [0, 0, -9.81]
