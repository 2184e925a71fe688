# MDP models and rewards of the ball-pushing problem (paper §2.3; reconstruction §5).
# Units: rho mm, speeds mm/s. A state is the tuple of nearest values of its features (row-major index).
models:
  M1:   # Table 3: rho in 50 mm steps -> 11 states; absolute vx actions -> 5 actions (55 pairs)
    features:
      - {name: rho, values: [0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]}
    action_kind: vx
    actions: [20, 40, 60, 80, 100]
    vx_min_mm_s: 20
    vx_max_mm_s: 100
  M2:   # Table 4: rho (11) x sign(vb - vx) (2) x current vx (5) -> 110 states; delta-vx actions -> 3 (330 pairs)
    features:
      - {name: rho, values: [0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]}
      - {name: dv_sign, values: [-1, 1]}
      - {name: vx, values: [20, 40, 60, 80, 100]}
    action_kind: dvx
    actions: [-20, 0, 20]
    vx_min_mm_s: 20
    vx_max_mm_s: 100
rewards:
  R1:   # Eq. (6): minus the predicted time to reach the ball, -rho/vx (s)
    kind: time_to_ball
    rho_th_mm: 500
    v_th_mm_s: 60
    r_lost: -2.0
    r_fast: 1.0
    r_slow: -1.0
  R2:   # Eq. (7): interval reward; (-2, +1, -1), rho_th 500 mm, v_th 60 mm/s (reconstruction §5, MED)
    kind: interval
    rho_th_mm: 500
    v_th_mm_s: 60
    r_lost: -2.0
    r_fast: 1.0
    r_slow: -1.0
