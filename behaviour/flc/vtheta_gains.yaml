# Table 2(b): zero-order TSK gains K_gamma(rho), K_phi_theta(rho) of the vtheta controller,
# vtheta = K_gamma * gamma - K_phi_theta * phi (Eq. 1; angles in deg, vtheta in deg/s).
# Rules [HIGH]: rho Low -> K_gamma High, K_phi Low; rho Med -> K_gamma Low, K_phi High;
#               rho High -> K_gamma High, K_phi Low.
# Numbers [MED], the authors' Oct-2014 code: K_gamma = 1; K_phi_theta = 0.3 * K_phi(rho) with
# K_phi = sigmo(rho, 50, -0.062) for rho < 200 mm (rising, w[2], w[3]) and sigmo(rho, 500, 0.02) beyond (falling,
# w[4], w[5]). Here 'rho Med' is exactly that K_phi, and 'rho Low' / 'rho High' are its complements on each side
# of the split, so the weighted average gives K_phi_theta = 0.3 * K_phi. The K_gamma levels are both 1 in the
# code (RECON: "High" and "Low" coincide).
name: vtheta_gains
doc: "K_phi_theta close to zero when rho is low or high (align to the ball), high at medium rho (align to the target)"
inputs:
  rho: {unit: mm, doc: "robot-ball distance"}
constants:
  rho_split_mm: 200.0
parameters:
  rho_rise_center_mm: {value: 50.0, lo: 0.0, hi: 190.0, doc: "w[2]: centre of the rising side of 'rho Med'"}
  rho_rise_slope_per_mm: {value: 0.062, lo: 0.005, hi: 0.2, doc: "w[3]: steepness of the rising side"}
  rho_fall_center_mm: {value: 500.0, lo: 250.0, hi: 1500.0, doc: "w[4]: centre of the falling side of 'rho Med'"}
  rho_fall_slope_per_mm: {value: 0.02, lo: 0.002, hi: 0.1, doc: "w[5]: steepness of the falling side"}
sets:
  rho:
    low: {kind: sigmoid_falling, args: {center: rho_rise_center_mm, slope: rho_rise_slope_per_mm, below: rho_split_mm}}
    med:
      kind: sigmoid_split
      args: {rise_center: rho_rise_center_mm, rise_slope: rho_rise_slope_per_mm, split: rho_split_mm,
             fall_center: rho_fall_center_mm, fall_slope: rho_fall_slope_per_mm}
    high: {kind: sigmoid_rising, args: {center: rho_fall_center_mm, slope: rho_fall_slope_per_mm, from: rho_split_mm}}
outputs:
  k_gamma:
    levels: {low: 1.0, high: 1.0}
    min: 0.0
    max: 5.0
    if_no_rule_fires: 1.0
    doc: "gain K_gamma in deg/s per deg"
  k_phi_theta:
    levels: {low: 0.0, high: 0.3}
    min: 0.0
    max: 5.0
    if_no_rule_fires: 0.0
    doc: "gain K_phi_theta in deg/s per deg"
rules:
  - {when: {rho: low}, then: {k_gamma: high, k_phi_theta: low}}
  - {when: {rho: med}, then: {k_gamma: low, k_phi_theta: high}}
  - {when: {rho: high}, then: {k_gamma: high, k_phi_theta: low}}
ordered:                     # the rising side of "rho Med" lies below its falling side (also kept by the ranges)
  - {lower: rho_rise_center_mm, upper: rho_fall_center_mm, min_gap: 0.0, doc: "rising centre below falling centre"}
