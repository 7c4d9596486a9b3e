# CAROCA (IRT Jules Verne / LIRMM) with its swivel pulleys, as CASPR models it (cable set
# "with_rotating_pulleys"): eight cables over pulleys of radius 45 mm whose swivel axes are
# vertical, the cable coming up the posts into each pulley (CASPR's cable_entry_vector
# [0, 0, 1]: the direction the cable travels as it enters, this model's pulley axis). Each
# anchor is CASPR's fixed_location, where the cable meets its pulley.
# Transcribed value for value; metres, kilograms, newtons, gravity 9.81 m/s^2 along -z.
# The platform: CASPR's bodies file holds two, its active "Large Platform (Gazebo sim)"
# (150 kg, paired there with its gazebo_sim cable set) and a commented-out "Small Platform"
# (30 kg, centre of mass 73.8 mm below the origin). This cable set's attachments span
# 0.32 m x 0.42 m x 0.21 m, the small platform's size, so the small platform is used.
# Derived figures: the source file states none.
version: 1
name: CAROCA with swivel pulleys (CASPR model)
source: >-
  CASPR (https://github.com/darwinlau/CASPR, BSD-3-Clause licence), commit a6971eeb65c4167ac856d147fc37443b07d0010d: data/model_config/models/SCDM/spatial_manipulators/CAROCA/CAROCA_cables.xml (cable set
  "with_rotating_pulleys": fixed_location, pulley_radius 0.045 m, cable_entry_vector [0, 0, 1],
  attachments, force_min 0 N, force_max 1000 N) and CAROCA_bodies.xml (the commented-out "Small
  Platform": mass 30 kg, com_location [0, 0, -0.0738]). Machine: L. Gagliardini,
  S. Caro, M. Gouttefarde, A. Girin, "Discrete reconfiguration planning for cable-driven
  parallel robots", Mechanism and Machine Theory 100, 2016.
description: >
  Eight cables, suspended, over 45 mm swivel pulleys with vertical axes; forces in newtons.
anchors:            # CASPR fixed_location of cables 1..8, m
  - [ 1.659, -2.850, 3.221]
  - [ 1.350, -3.159, 3.221]
  - [-1.350, -3.159, 3.221]
  - [-1.659, -2.850, 3.221]
  - [-1.659,  2.850, 3.221]
  - [-1.350,  3.159, 3.221]
  - [ 1.359,  3.159, 3.221]
  - [ 1.659,  2.850, 3.221]
attachments:        # m
  - [ 0.16,  0.14,  0.105]
  - [-0.13, -0.21, -0.105]
  - [ 0.13, -0.21,  0.105]
  - [-0.16,  0.14, -0.105]
  - [-0.16, -0.14,  0.105]
  - [ 0.13,  0.21, -0.105]
  - [-0.13,  0.21,  0.105]
  - [ 0.16, -0.14, -0.105]
mass: 30
center_of_mass: [0, 0, -0.0738]
tension_min: 0
tension_max: 1000
gravity: [0, 0, -9.81]
pulleys: {radius: 0.045, axis: [0, 0, 1]}
