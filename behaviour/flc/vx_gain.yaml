# Table 1: zero-order TSK gain K_rho(gamma, phi) of the vx controller, vx = K_rho * rho (Eq. 1 with adaptive gain).
# Structure and numbers: paper-reconstruction.md §2 [MED], the authors' FLC_dribbling.m (Oct 2014) with the
# parameter vector w of W-FLC-RC2014.mat: w[6] = phi Zero sigma, w[7..8] = gamma Low centre/sigma,
# w[9..10] = gamma High centre/sigma. Consequents Z = 0, L = 0.9, H = 3.0 (mm/s per mm).
# The rule-table layout in the paper is unverified (RECON); tuning ranges are RECON.
name: vx_gain
doc: "K_rho: very low gain when the robot is very misaligned to the ball (|gamma| large), else straight and fast"
inputs:
  gamma: {unit: deg, doc: "robot-ball angle"}
  phi: {unit: deg, doc: "robot-ball-target complementary angle"}
constants:
  zero_deg: 0.0
parameters:
  phi_zero_sigma_deg: {value: 5.0, lo: 1.0, hi: 30.0, doc: "w[6]: width of 'phi Zero'"}
  gamma_low_center_deg: {value: 20.0, lo: 5.0, hi: 60.0, doc: "w[7]: centre of 'gamma +-Low'"}
  gamma_low_sigma_deg: {value: 10.0, lo: 2.0, hi: 40.0, doc: "w[8]: width of 'gamma +-Low'"}
  gamma_high_center_deg: {value: 90.0, lo: 45.0, hi: 150.0, doc: "w[9]: centre of 'gamma +-High'"}
  gamma_high_sigma_deg: {value: 50.0, lo: 10.0, hi: 100.0, doc: "w[10]: width of 'gamma +-High'"}
sets:
  phi:
    neg: {kind: gauss_complement, args: {center: zero_deg, sigma: phi_zero_sigma_deg, below: zero_deg}}
    zero: {kind: gauss, args: {center: zero_deg, sigma: phi_zero_sigma_deg}}
    pos: {kind: gauss_complement, args: {center: zero_deg, sigma: phi_zero_sigma_deg, from: zero_deg}}
  gamma:
    neg_high: {kind: gauss, args: {center: -gamma_high_center_deg, sigma: gamma_high_sigma_deg}}
    neg_low: {kind: gauss, args: {center: -gamma_low_center_deg, sigma: gamma_low_sigma_deg}}
    pos_low: {kind: gauss, args: {center: gamma_low_center_deg, sigma: gamma_low_sigma_deg}}
    pos_high: {kind: gauss, args: {center: gamma_high_center_deg, sigma: gamma_high_sigma_deg}}
outputs:
  k_rho:
    levels: {zero: 0.0, low: 0.9, high: 3.0}
    min: 0.0
    max: 3.0
    if_no_rule_fires: 0.0
    doc: "gain K_rho in mm/s per mm"
rules:
  - {when: {gamma: neg_high, phi: neg}, then: {k_rho: low}}
  - {when: {gamma: neg_high, phi: zero}, then: {k_rho: zero}}
  - {when: {gamma: neg_high, phi: pos}, then: {k_rho: zero}}
  - {when: {gamma: neg_low, phi: neg}, then: {k_rho: high}}
  - {when: {gamma: neg_low, phi: zero}, then: {k_rho: high}}
  - {when: {gamma: neg_low, phi: pos}, then: {k_rho: zero}}
  - {when: {gamma: pos_low, phi: neg}, then: {k_rho: zero}}
  - {when: {gamma: pos_low, phi: zero}, then: {k_rho: high}}
  - {when: {gamma: pos_low, phi: pos}, then: {k_rho: high}}
  - {when: {gamma: pos_high, phi: neg}, then: {k_rho: zero}}
  - {when: {gamma: pos_high, phi: zero}, then: {k_rho: zero}}
  - {when: {gamma: pos_high, phi: pos}, then: {k_rho: low}}
ordered:                     # Table 1's labels keep their meaning: "gamma Low" is centred nearer 0 than "gamma High"
  - {lower: gamma_low_center_deg, upper: gamma_high_center_deg, min_gap: 10.0,
     doc: "gamma Low centred below gamma High (RECON gap: the sets stay distinct, 10 deg = the untuned Low width)"}
