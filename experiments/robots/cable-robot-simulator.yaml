# The CableRobot Simulator (Max Planck Institute for Biological Cybernetics), an eight-cable
# motion simulator in a hall of about 12 m x 15 m x 8 m, as CASPR models it (cable set
# "original"). Transcribed value for value; metres, kilograms, newtons, gravity 9.81 m/s^2
# along -z. CASPR's 100 kg platform is a placeholder of its model, transcribed as it is: the
# machine's cabin with a passenger is heavier, which the source does not state.
# Derived figures: the source file states none.
version: 1
name: CableRobot Simulator (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/The_Cable_Robot_Simulator/The_Cable_Robot_Simulator_cables.xml
  (cable set "original", force_min 1000 N, force_max 14000 N) and
  The_Cable_Robot_Simulator_bodies.xml (mass 100 kg, centre of mass at the origin). Machine:
  P. Miermeister, M. Laechele, R. Boss, C. Masone, C. Schenk, J. Tesch, M. Kerger, H. Teufel,
  A. Pott, H. H. Buelthoff, "The CableRobot Simulator: large scale motion platform based on
  cable robot technology", Proc. IEEE/RSJ IROS 2016, pp. 3024-3029.
description: >
  Eight cables, fully constrained (four upper, four lower anchors); forces in newtons.
anchors:            # CASPR cables 1..8, m
  - [ 0.8,  14.9, 7.9]
  - [ 0.8,  14.9, 0.6]
  - [11.3,  14.6, 7.9]
  - [11.3,  14.6, 1.2]
  - [11.2,   0.6, 7.9]
  - [11.2,   0.5, 1.2]
  - [ 0.42,  0.5, 8.0]
  - [ 0.42,  0.5, 0.7]
attachments:        # m
  - [-1.4,  0.5, -0.7]
  - [-0.8,  1.2,  0.7]
  - [ 1.5,  0.4, -0.7]
  - [ 1.0,  1.1,  0.7]
  - [ 0.8, -1.3, -0.7]
  - [ 1.4, -0.6,  0.7]
  - [-0.9, -1.2, -0.7]
  - [-1.4, -0.4,  0.7]
mass: 100
center_of_mass: [0, 0, 0]
tension_min: 1000
tension_max: 14000
gravity: [0, 0, -9.81]
