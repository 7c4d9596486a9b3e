# IPAnema 1 (Fraunhofer IPA) as CASPR models it (cable set "original"): eight cables from the
# corners of a 4 m x 3 m x 2 m frame to a small platform whose attachments all lie in one plane.
# Transcribed value for value; metres, kilograms, newtons, gravity 9.81 m/s^2 along -z.
# Derived figures: the source file states none. CASPR's model is coarser than the machine (a
# 0.12 m square platform, round anchor coordinates): what a user compares here is CASPR's
# IPAnema 1, not a survey of the robot.
version: 1
name: IPAnema 1 (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/IPAnema_1/IPAnema_1_cables.xml (cable
  set "original", force_min 0 N, force_max 720 N) and IPAnema_1_bodies.xml (mass 25 kg, centre
  of mass at the platform origin). Machine: A. Pott, H. Mutherich, W. Kraus, V. Schmidt,
  P. Miermeister, A. Verl, "IPAnema: a family of cable-driven parallel robots for industrial
  applications", Cable-Driven Parallel Robots, Springer, 2013, pp. 119-134.
description: >
  Eight cables, fully constrained (four anchors at z = 2 m, four at z = 0 m); forces in newtons.
anchors:            # CASPR cables 1..8, m
  - [-2.0,  1.5, 2.0]
  - [ 2.0,  1.5, 2.0]
  - [ 2.0, -1.5, 2.0]
  - [-2.0, -1.5, 2.0]
  - [-2.0,  1.5, 0.0]
  - [ 2.0,  1.5, 0.0]
  - [ 2.0, -1.5, 0.0]
  - [-2.0, -1.5, 0.0]
attachments:        # m
  - [-0.06,  0.06, 0.0]
  - [ 0.06,  0.06, 0.0]
  - [ 0.06, -0.06, 0.0]
  - [-0.06, -0.06, 0.0]
  - [-0.06,  0.06, 0.0]
  - [ 0.06,  0.06, 0.0]
  - [ 0.06, -0.06, 0.0]
  - [-0.06, -0.06, 0.0]
mass: 25.0
center_of_mass: [0, 0, 0]
tension_min: 0
tension_max: 720
gravity: [0, 0, -9.81]
