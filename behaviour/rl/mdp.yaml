# MDP models and rewards of the ball-pushing problem (paper §2.3; reconstruction §5).
# Units: rho mm, speeds mm/s. A state is the tuple of nearest values of its features (row-major index).
# vx_range: paper — the speeds below are the model's; walk — the model spans vx_min .. the walk's forward maximum
# (motion.walking.max_speed_forward_mm_s, read when the model is built; not repeated here): its speeds are written
# on the paper's scale [vx_min, vx_max] and stretched affinely onto [vx_min, walk maximum] — an absolute speed v
# (vx actions, the vx feature) to vx_min + (v - vx_min) k, an increment dv (dvx actions) to dv k, with
# k = (walk max - vx_min) / (vx_max - vx_min). Rule: the same number of actions and feature values as the paper's
# model, evenly spaced over the longer range (M1-fast at 300 mm/s: 20, 90, 160, 230, 300; M2-fast: dvx -70, 0, 70),
# so the fast models are exactly as hard to learn as M1 and M2 (55 and 330 state-action pairs).
models:
  M1:   # Table 3: rho in 50 mm steps -> 11 states; absolute vx actions -> 5 actions (55 pairs)
    features:
      - {name: rho, values: [0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]}
    action_kind: vx
    actions: [20, 40, 60, 80, 100]
    vx_min_mm_s: 20
    vx_max_mm_s: 100
    vx_range: paper
  M2:   # Table 4: rho (11) x sign(vb - vx) (2) x current vx (5) -> 110 states; delta-vx actions -> 3 (330 pairs)
    features:
      - {name: rho, values: [0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]}
      - {name: dv_sign, values: [-1, 1]}
      - {name: vx, values: [20, 40, 60, 80, 100]}
    action_kind: dvx
    actions: [-20, 0, 20]
    vx_min_mm_s: 20
    vx_max_mm_s: 100
    vx_range: paper
  M1-fast:   # M1 over the walk's range (issue 20): the same 11 rho states x 5 actions, stretched to the walk maximum
    features:
      - {name: rho, values: [0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]}
    action_kind: vx
    actions: [20, 40, 60, 80, 100]
    vx_min_mm_s: 20
    vx_max_mm_s: 100
    vx_range: walk
  M2-fast:   # M2 over the walk's range: the vx feature values and the dvx increments stretched alike
    features:
      - {name: rho, values: [0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500]}
      - {name: dv_sign, values: [-1, 1]}
      - {name: vx, values: [20, 40, 60, 80, 100]}
    action_kind: dvx
    actions: [-20, 0, 20]
    vx_min_mm_s: 20
    vx_max_mm_s: 100
    vx_range: walk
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
