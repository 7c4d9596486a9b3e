# CoGiRo, the LIRMM/Tecnalia cable-suspended robot, as CASPR models it: eight cables from the
# top of a 15 m x 11 m x 6 m frame to a platform, anchors with millimetre decimals (surveyed
# values, not a design's round numbers). Transcribed value for value; units as the source
# (metres, kilograms, newtons), gravity 9.81 m/s^2 along -z as CASPR applies it.
# Derived figures: the source file states none (no workspace volume or tension range beyond
# the limits below); the paper's scaled robot is cogiro-scaled.yaml.
version: 1
name: CoGiRo (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/CoGiRo/CoGiRo_cables.xml (cable set
  "original": anchors, attachments, force_min 100 N, force_max 5000 N) and CoGiRo_bodies.xml
  (mass 91.058 kg, centre of mass, inertia about the centre of mass). Machine: M. Gouttefarde,
  J.-F. Collard, N. Riehl, C. Baradat, "Geometry selection of a redundantly actuated
  cable-suspended parallel robot", IEEE Transactions on Robotics 31(2), 2015.
description: >
  Eight cables, suspended (every anchor 5.39-5.42 m above the floor), platform frame at the
  lower face of the platform (CASPR's joint frame); forces in newtons.
anchors:            # CASPR cables 1..8, link 0 (world frame), m
  - [-7.1775, -5.4361, 5.3911]
  - [-7.4594, -5.1504, 5.3999]
  - [-7.3911,  5.1940, 5.3976]
  - [-7.1026,  5.4753, 5.4094]
  - [ 7.2398,  5.3759, 5.4093]
  - [ 7.5208,  5.0851, 5.4200]
  - [ 7.4461, -5.2539, 5.3874]
  - [ 7.1608, -5.5342, 5.3973]
attachments:        # CASPR cables 1..8, link 1 (platform frame), m
  - [ 0.5032, -0.4928,  0.0000]
  - [-0.5097,  0.3508,  0.9976]
  - [-0.5032, -0.2700,  0.0000]
  - [ 0.4960,  0.3561,  0.9996]
  - [-0.5032,  0.4928,  0.0000]
  - [ 0.4998, -0.3404,  0.9991]
  - [ 0.5021,  0.2750, -0.0007]
  - [-0.5045, -0.3463,  0.9976]
mass: 91.058
center_of_mass: [-0.034, -0.013, 0.264]
tension_min: 100
tension_max: 5000
gravity: [0, 0, -9.81]
inertia:            # about the centre of mass, kg m^2, as CASPR's tensor [Ixx Ixy Ixz; ...]
  tensor:
    - [36.598, -0.453,  3.012]
    - [-0.453, 35.982, -1.539]
    - [ 3.012, -1.539, 25.439]
  gravity_acceleration: 9.81
