# The cables as they are: the paper's robot (Birglen & Gouttefarde, scaled CoGiRo, 40 kg,
# tensions in [0, 200] kgf) with CoGiRo's 4 mm steel cable, every tension-distribution family
# of experiments/methods-paper-grid.yaml on the paper's 75 mm box. For each method's tensions
# at each admissible pose: the platform's stiffness K(f) (elastic plus geometric part) and
# each cable's elastic catenary (its sag, and how far the straight-cable model's wrench is off).
#
# Cable data: 0.064 kg/m and a metallic cross-section A = 8.2051e-6 m², the figures the
# project's issue on cable physics quotes for CoGiRo's 4 mm steel cable. The modulus is not in
# that quote: E = 102 GPa is assumed here (a common effective modulus of a steel wire rope,
# well below the 200 GPa of the steel itself), so EA = 102e9 × 8.2051e-6 N = 836,920 N
# = 85,342 kgf in the robot's force unit. Replace it with your cable's measured EA.
#
# Two robots: the cable as it is (with a stiffness workspace), and the same with lower tension
# limits raised, pose by pose, to the tension at which each cable's catenary sags at most 10 mm
# (so the static workspace and every method's limits follow the sag bound).
version: 1
name: cable-physics
description: The paper robot with CoGiRo's 4 mm steel cable; stiffness and sag at each method's tensions.
robots:
  - id: cogiro-steel
    file: robots/cogiro-scaled.yaml
    cables:
      density: 0.064          # kg/m
      axial_stiffness: 85342  # EA, kgf (E = 102 GPa assumed, A = 8.2051e-6 m²)
      diameter: 0.004
      sag_bound: 0.01         # m: the report's share of admissible poses within 10 mm of sag
      # The stiffness workspace: poses where a 10 kgf force moves the platform at most 1 mm in
      # its softest direction (K_t >= 10,000 kgf/m) and a 3 kgf·m moment turns it at most
      # 1 mrad (K_r >= 3,000 kgf·m/rad), at the method's tensions.
      stiffness_bound: {translation: 10000, rotation: 3000}
  - id: cogiro-steel-sag-floor
    file: robots/cogiro-scaled.yaml
    cables:
      density: 0.064
      axial_stiffness: 85342
      diameter: 0.004
      tension_min_from:
        max_sag: 0.01         # m: each cable's lower limit is the tension sagging 10 mm
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.075
    convention: colon
  - name: slice-z1.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 1.25
    step: 0.05
methods:
  - family: pnorm
    p: [2, 4, inf]
    constraint: [none, lower, box]
    reference: [zero, mid]
  - family: barycenter
    variant: [centroid, vertex-mean]
  - family: closed-form
    variant: [cf, icf, puncture]
  - family: optimally-safe
    alpha: [0, 1, 2]
  - family: analytic-centre
  - family: dykstra
    reference: [zero, mid]
  - family: alternating-projection
    reference: mid
tolerance: 1.0e-6
outputs:
  per_pose: none
  admissibility: true
