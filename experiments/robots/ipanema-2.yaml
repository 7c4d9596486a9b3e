# IPAnema 2 (Fraunhofer IPA) as CASPR models it (cable set "original"): eight cables from an
# 8 m x 6 m frame (four anchors at z = 5 m, four at z = 1 m) to a 1.5 m wide platform.
# Transcribed value for value; metres, kilograms, newtons, gravity 9.81 m/s^2 along -z.
# Derived figures: the source file states none.
version: 1
name: IPAnema 2 (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/IPAnema_2/IPAnema_2_cables.xml (cable
  set "original", force_min 0 N, force_max 200 N) and IPAnema_2_bodies.xml (mass 10 kg, centre
  of mass 0.5 m above the platform origin). Machine: A. Pott et al., "IPAnema: a family of
  cable-driven parallel robots for industrial applications", Cable-Driven Parallel Robots,
  Springer, 2013, pp. 119-134.
description: >
  Eight cables, fully constrained (four upper, four lower anchors); forces in newtons.
anchors:            # CASPR cables 1..8, m
  - [-4.0,  3.0, 5.0]
  - [ 4.0,  3.0, 5.0]
  - [ 4.0, -3.0, 5.0]
  - [-4.0, -3.0, 5.0]
  - [-4.0,  3.0, 1.0]
  - [ 4.0,  3.0, 1.0]
  - [ 4.0, -3.0, 1.0]
  - [-4.0, -3.0, 1.0]
attachments:        # m
  - [-0.65,  0.125, 0.25]
  - [ 0.65,  0.125, 0.25]
  - [ 0.65, -0.125, 0.25]
  - [-0.65, -0.125, 0.25]
  - [-0.75,  0.10,  0.75]
  - [ 0.75,  0.10,  0.75]
  - [ 0.75, -0.10,  0.75]
  - [-0.75, -0.10,  0.75]
mass: 10.0
center_of_mass: [0, 0, 0.5]
tension_min: 0
tension_max: 200
gravity: [0, 0, -9.81]
