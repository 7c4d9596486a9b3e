# Birglen & Gouttefarde, exactly: the scaled CoGiRo, 40 kg, tensions in [0, 200] kg, the box
# -4.6 <= x <= 4.6, -1.8 <= y <= 1.8, 0 <= z <= 2.5 at 75 mm (MATLAB colon convention,
# 123 x 49 x 34 = 204,918 poses), identity orientation, and all 44 p-norm variants of
# Tables 3-7 plus p = 1000 of Fig. 6. Slices at z = 0.25, 1.25, 2.25 m (Figs. 3-5) use a
# 50 mm step.
version: 1
name: paper
description: Reproduction of Birglen & Gouttefarde, Tables 3-7 and Figs. 3-6.
robots:
  - id: cogiro-scaled
    file: robots/cogiro-scaled.yaml
pose_sets:
  - name: grid
    kind: box
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: {min: 0.0, max: 2.5}
    step: 0.075
    convention: colon
  - name: slice-z0.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 0.25
    step: 0.05
  - name: slice-z1.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 1.25
    step: 0.05
  - name: slice-z2.25
    kind: slice
    x: {min: -4.6, max: 4.6}
    y: {min: -1.8, max: 1.8}
    z: 2.25
    step: 0.05
methods:
  - family: pnorm
    p: [2, 3, 4, 5, 6, 7, 8, 9, 10, 1000, inf]
    constraint: [none, lower]
    reference: [zero, mid]
tolerance: 1.0e-6
published:
  source: Birglen & Gouttefarde, Tables 3-7 (percent of the discretized box; mu in kg)
  pose_set: grid
  static_workspace: 71.9
  # The paper's names for its groups of variants and for its figures and tables.
  series:
    - {label: Table 3, family: pnorm, params: {constraint: none, reference: zero}}
    - {label: Table 4, family: pnorm, params: {constraint: lower, reference: zero}}
    - {label: Table 5, family: pnorm, params: {constraint: none, reference: mid}}
    - {label: Table 6, family: pnorm, params: {constraint: lower, reference: mid}}
  figures: {coverage: Fig. 6, mu: Table 7, slices: Figs. 3-5}
  methods:
    pnorm-p2-none-zero: {percent: 60.3, mu: 91.6}
    pnorm-p3-none-zero: {percent: 55.0, mu: 90.7}
    pnorm-p4-none-zero: {percent: 51.6, mu: 90.4}
    pnorm-p5-none-zero: {percent: 50.0, mu: 90.4}
    pnorm-p6-none-zero: {percent: 48.6, mu: 90.4}
    pnorm-p7-none-zero: {percent: 47.3, mu: 90.4}
    pnorm-p8-none-zero: {percent: 46.4, mu: 90.4}
    pnorm-p9-none-zero: {percent: 45.3, mu: 90.4}
    pnorm-p10-none-zero: {percent: 44.8, mu: 90.4}
    pnorm-pinf-none-zero: {percent: 38.5, mu: 90.6}
    pnorm-p2-lower-zero: {percent: 71.9, mu: 92.7}
    pnorm-p3-lower-zero: {percent: 71.9, mu: 92.7}
    pnorm-p4-lower-zero: {percent: 71.9, mu: 92.9}
    pnorm-p5-lower-zero: {percent: 71.9, mu: 93.1}
    pnorm-p6-lower-zero: {percent: 71.9, mu: 93.3}
    pnorm-p7-lower-zero: {percent: 71.9, mu: 93.5}
    pnorm-p8-lower-zero: {percent: 71.9, mu: 93.6}
    pnorm-p9-lower-zero: {percent: 71.9, mu: 93.8}
    pnorm-p10-lower-zero: {percent: 71.9, mu: 93.8}
    pnorm-pinf-lower-zero: {percent: 71.9, mu: 94.8}
    pnorm-p2-none-mid: {percent: 47.8, mu: 91.2}
    pnorm-p3-none-mid: {percent: 57.6, mu: 90.8}
    pnorm-p4-none-mid: {percent: 60.7, mu: 90.7}
    pnorm-p5-none-mid: {percent: 62.3, mu: 90.6}
    pnorm-p6-none-mid: {percent: 63.1, mu: 90.6}
    pnorm-p7-none-mid: {percent: 63.5, mu: 90.5}
    pnorm-p8-none-mid: {percent: 64.1, mu: 90.5}
    pnorm-p9-none-mid: {percent: 64.4, mu: 90.5}
    pnorm-p10-none-mid: {percent: 64.8, mu: 90.5}
    pnorm-pinf-none-mid: {percent: 71.9, mu: 90.5}
    pnorm-p2-lower-mid: {percent: 71.9, mu: 94.1}
    pnorm-p3-lower-mid: {percent: 71.9, mu: 92.4}
    pnorm-p4-lower-mid: {percent: 71.9, mu: 91.9}
    pnorm-p5-lower-mid: {percent: 71.9, mu: 91.7}
    pnorm-p6-lower-mid: {percent: 71.9, mu: 91.5}
    pnorm-p7-lower-mid: {percent: 71.9, mu: 91.4}
    pnorm-p8-lower-mid: {percent: 71.9, mu: 91.4}
    pnorm-p9-lower-mid: {percent: 71.9, mu: 91.3}
    pnorm-p10-lower-mid: {percent: 71.9, mu: 91.3}
    pnorm-pinf-lower-mid: {percent: 71.9, mu: 90.5}
discussion: |
  Every qualitative result of the paper is reproduced: the sign-constrained variants reach the
  whole static workspace for every p, the unconstrained absolute percentages fall as p grows, the
  relative ones rise towards W_S, the unconstrained relative infinity norm reaches W_S exactly, and
  mu varies little between methods. The absolute percentages are not: our W_S on the colon grid is
  74.25 % where the paper reports 71.9 %, and every percentage is 2 to 4 points above the paper's.
  An independent NumPy/SciPy computation gives the same 74.25 % and 64.13 % on this grid.

  Two companion experiments look for the cause (reports/sensitivity-grid, reports/sensitivity-limits).
  The grid convention and step move W_S by about one point at most (73.0 % to 74.3 %, 78 % for the
  strictly open box), and neither the upper limit nor the payload matters because no upper limit is
  active. A minimum tension of about 0.3 kg instead of 0 gives W_S = 71.8 %, close to the paper's
  71.9 %, but then the unconstrained 2-norm gives 62.5 %, not 60.3 %: a small positive tension floor
  or feasibility margin in the paper's computation would explain its W_S, not all of Table 3.

  The recommendation that opens this report agrees with the paper's conclusion. The unconstrained
  Euclidean norm, which the paper finds attractive for its simplicity, is on the front as one of
  the fastest methods; the unconstrained relative infinity norm, the paper's perfect score, is on
  the front as the one method that covers all of W_S; the sign-constrained p-norms, which the paper
  finds very effective, each miss one pose of W_S (at the admissibility tolerance), and all but the
  sign-constrained relative infinity norm are ruled out by the unconstrained one, which covers that
  pose too at no greater worst-case time; and the mean mu of every method lies within 5 % of mu's
  ceiling of every other, the paper's "variations of similar magnitudes".

  One statement of the paper does not hold: the unconstrained relative infinity-norm problem does
  reduce to Cadzow's minimum-effort problem by the shift x = f - f_mid (w becomes w - W f_mid);
  cablebench solves it that way, and the conformance suite checks it against two LP solvers.
