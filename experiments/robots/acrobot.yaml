# ACROBOT (IRT Jules Verne / LS2N), a reconfigurable eight-cable robot in a 1.2 m frame, as
# CASPR models it. Transcribed value for value; metres, kilograms, newtons, gravity
# 9.81 m/s^2 along -z. The platform frame is at a corner of the platform (every attachment
# has coordinates from 0 to 0.354 m), hence the offset centre of mass.
# Derived figures: the source file states none. CASPR's 1 kg mass is transcribed as it is.
version: 1
name: ACROBOT (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/ACROBOT/ACROBOT_cables.xml (cable set
  "original", force_min 0 N, force_max 80 N) and ACROBOT_bodies.xml (mass 1 kg, com_location
  [0.1645, 0.177, 0.149]). Machine: L. Gagliardini, S. Caro, M. Gouttefarde, A. Girin,
  "A reconfiguration strategy for reconfigurable cable-driven parallel robots", Proc. IEEE
  ICRA 2015, pp. 1613-1620.
description: >
  Eight cables, suspended (every anchor at z = 1.165 m); forces in newtons.
anchors:            # CASPR cables 1..8, m
  - [0.095, 0.040, 1.165]
  - [0.045, 0.100, 1.165]
  - [0.045, 1.040, 1.165]
  - [0.095, 1.095, 1.165]
  - [1.035, 1.095, 1.165]
  - [1.085, 1.040, 1.165]
  - [1.090, 0.095, 1.165]
  - [1.035, 0.045, 1.165]
attachments:        # m
  - [0.306, 0.000, 0.137]
  - [0.000, 0.327, 0.013]
  - [0.000, 0.025, 0.137]
  - [0.302, 0.354, 0.011]
  - [0.013, 0.354, 0.138]
  - [0.329, 0.025, 0.012]
  - [0.328, 0.332, 0.137]
  - [0.028, 0.000, 0.012]
mass: 1.0
center_of_mass: [0.1645, 0.177, 0.149]
tension_min: 0
tension_max: 80
gravity: [0, 0, -9.81]
