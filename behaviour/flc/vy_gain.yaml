# Table 2(a): zero-order TSK gain K_phi_y(|phi|, rho) of the vy controller, vy = -K_phi_y * phi (Eq. 1).
# Rules: the paper's four rules as read in paper-reconstruction.md §2 [LOW]:
#   |phi| Low & rho Low -> Low; |phi| Low & rho High -> Zero; |phi| High & rho High -> Zero; |phi| High & rho Low -> High.
# Numbers [MED]: the authors' Oct-2014 code uses K_phi_y = sigmo(rho, 650 mm, 0.0085) (w[0], w[1]) and
# vy = -1 * K_phi_y * phi (phi in deg, vy in mm/s). With the consequents Low = High = 1 (RECON) and the rho sets
# Low/High complementary, this rule base reproduces that code exactly: the |phi| sets cancel out of the weighted
# average. Their width is therefore a constant, not a tuned parameter.
name: vy_gain
doc: "K_phi_y: goes to zero when the ball is far, avoiding lateral steps that slow the gait down"
inputs:
  abs_phi: {unit: deg, doc: "|phi|"}
  rho: {unit: mm, doc: "robot-ball distance"}
constants:
  zero_deg: 0.0
  abs_phi_low_sigma_deg: 5.0
parameters:
  rho_center_mm: {value: 650.0, lo: 200.0, hi: 1500.0, doc: "w[0]: crossover of 'rho Low'/'rho High'"}
  rho_slope_per_mm: {value: 0.0085, lo: 0.001, hi: 0.05, doc: "w[1]: steepness of the rho sets"}
sets:
  abs_phi:
    low: {kind: gauss, args: {center: zero_deg, sigma: abs_phi_low_sigma_deg}}
    high: {kind: gauss_complement, args: {center: zero_deg, sigma: abs_phi_low_sigma_deg}}
  rho:
    low: {kind: sigmoid_falling, args: {center: rho_center_mm, slope: rho_slope_per_mm}}
    high: {kind: sigmoid_rising, args: {center: rho_center_mm, slope: rho_slope_per_mm}}
outputs:
  k_phi_y:
    levels: {zero: 0.0, low: 1.0, high: 1.0}
    min: 0.0
    max: 10.0
    if_no_rule_fires: 0.0
    doc: "gain K_phi_y in mm/s per deg"
rules:
  - {when: {abs_phi: low, rho: low}, then: {k_phi_y: low}}
  - {when: {abs_phi: low, rho: high}, then: {k_phi_y: zero}}
  - {when: {abs_phi: high, rho: high}, then: {k_phi_y: zero}}
  - {when: {abs_phi: high, rho: low}, then: {k_phi_y: high}}
ordered: []                  # one rho centre only: nothing to keep in order
