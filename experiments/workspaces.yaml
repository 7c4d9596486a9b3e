# The workspaces every peer computes besides the static one, side by side on the paper's robot
# and on CoGiRo as CASPR models it:
# - interference-free: no two cables closer than `clearance`, no cable entering the platform's
#   body, neither a cable nor the body meeting a box of the environment;
# - dynamic-feasible: every platform acceleration of a box producible with admissible tensions;
# and the hull of each by ray bisection, compared with its grid's count x cell volume.
#
# Assumptions (neither paper nor CASPR gives these):
# - The platform body is the convex hull of the attachment points: the smallest convex platform
#   that carries them, so a cable found entering it would enter any real platform too.
# - The scaled robot's inertia is that of trajectories.yaml: its 40 kg as a uniform box of
#   0.6 x 0.6 x 0.4 m (I = m (b^2 + c^2) / 12). CoGiRo's is CASPR's (in its robot file).
# - The obstacle is a machine of 1 m x 1 m x 1 m (2 m x 2 m x 2 m for CoGiRo) on the floor at
#   the middle of the frame; the cables and the platform body must clear it.
# Accelerations are in m/s^2 and rad/s^2 for both robots.
version: 1
name: workspaces
description: Interference-free and dynamic-feasible workspaces beside the static one, with the hull of each by ray bisection, on the paper's robot (the 75 mm grid) and on CoGiRo (CASPR model).
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
    pose_sets: [grid]
    inertia: {diagonal: [1.7333, 1.7333, 2.4]}
    platform_body:
      - [0.25, -0.25, 0.00]
      - [-0.25, 0.17, 0.50]
      - [-0.25, -0.13, 0.00]
      - [0.25, 0.17, 0.50]
      - [-0.25, 0.25, 0.00]
      - [0.25, -0.17, 0.50]
      - [0.25, 0.13, 0.00]
      - [-0.25, -0.17, 0.50]
    obstacles:
      - {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 1.0]}
  - id: cogiro
    file: robots/cogiro.yaml
    pose_sets: [box-cogiro]
    platform_body:
      - [0.5032, -0.4928, 0.0000]
      - [-0.5097, 0.3508, 0.9976]
      - [-0.5032, -0.2700, 0.0000]
      - [0.4960, 0.3561, 0.9996]
      - [-0.5032, 0.4928, 0.0000]
      - [0.4998, -0.3404, 0.9991]
      - [0.5021, 0.2750, -0.0007]
      - [-0.5045, -0.3463, 0.9976]
    obstacles:
      - {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 2.0]}
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.075
    convention: colon
  - name: box-cogiro
    kind: box
    x: {min: -7.52, max: 7.52, count: 40}
    y: {min: -5.53, max: 5.48, count: 30}
    z: {min: 0.0, max: 5.42, count: 24}
    convention: linspace
  # The hull by ray bisection of every method, beside each robot's grid: 2,562 rays, 6
  # bisection steps, clipped to the grid's cells.
  - name: hull
    kind: hull
    within: grid
    center: [0, 0, 1.25]
    subdivisions: 4
    depth: 6
  - name: hull-cogiro
    kind: hull
    within: box-cogiro
    center: [0, 0, 2.71]
    subdivisions: 4
    depth: 6
methods:
  - family: interference-free
    clearance: [0, 0.01]
  - family: dynamic-feasible
    acceleration: [[1, 1, 1, 0, 0, 0], [2, 2, 2, 0, 0, 0], [2, 2, 2, 1, 1, 1]]
tolerance: 1.0e-6
