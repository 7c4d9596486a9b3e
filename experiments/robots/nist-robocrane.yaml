# The NIST RoboCrane, a six-cable suspended Stewart platform (three anchor points, each with
# two cables), as CASPR models it. Transcribed value for value; metres, kilograms, newtons,
# gravity 9.81 m/s^2 along -z. Six cables for six degrees of freedom: W is square, so the
# tensions are unique where W is invertible and a tension-distribution method has no freedom
# to use. CASPR's limits differ by cable (1000 N for cables 1 and 3, 5000 N for the others)
# and its 1 kg mass is a placeholder: both transcribed as they are.
# Derived figures: the source file states none.
version: 1
name: NIST RoboCrane (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/NIST_ROBOCRANE/NIST_RoboCrane_cables.xml
  (cable set "original") and NIST_RoboCrane_bodies.xml (mass 1 kg, centre of mass at the
  origin). Machine: J. S. Albus, R. V. Bostelman, N. Dagalakis, "The NIST RoboCrane", Journal
  of Robotic Systems 10(5), 1993, pp. 709-724.
description: >
  Six cables in pairs from three anchors at z = 3 m to a triangular platform; forces in newtons.
anchors:            # CASPR cables 1..6, m
  - [-3.0, -1.7321, 3.0]
  - [-3.0, -1.7321, 3.0]
  - [ 3.0, -1.7321, 3.0]
  - [ 3.0, -1.7321, 3.0]
  - [ 0.0,  3.4642, 3.0]
  - [ 0.0,  3.4642, 3.0]
attachments:        # m
  - [ 0.00, -0.8660, 0.0]
  - [-0.75,  0.4330, 0.0]
  - [ 0.00, -0.8660, 0.0]
  - [ 0.75,  0.4330, 0.0]
  - [-0.75,  0.4330, 0.0]
  - [ 0.75,  0.4330, 0.0]
mass: 1.0
center_of_mass: [0, 0, 0]
tension_min: 0
tension_max: [1000, 5000, 1000, 5000, 5000, 5000]
gravity: [0, 0, -9.81]
