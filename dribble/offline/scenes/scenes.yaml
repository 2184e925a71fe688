# Dribbling scenes (paper Fig. 3), on the configured field (section `field`: the paper's 6 x 4 m field by default);
# the target is the opponent goal centre (3000, 0). Field frame: origin at the field centre, x towards the opponent
# goal. Coordinates are RECON (paper-reconstruction.md §7: not recovered; chosen so that scene 1's walk without
# the ball is 3.3 m, i.e. t_walk = 33 s at 100 mm/s as the paper reports; scene 3 is given the large initial phi
# the paper describes). The one definition of the scenes: validation, the FLC comparison, training and tuning
# use it. Add scenes here or in a file of your own with the same layout (--scenes-file).
indices:
  fault_rho_mm: 500.0       # % faults threshold rho_th (paper-reconstruction.md §6 [MED])
jitter:                     # every validation run and training episode starts jittered (uniform, seeded by the run)
  robot_xy_mm: 100.0        # RECON: placement by hand on a real field is good to about +-10 cm, +-10 deg
  robot_theta_deg: 10.0
  ball_xy_mm: 100.0
reference_walk:             # t_walk: the dribbling behaviour walks the path behind a ghost ball (no real ball)
  lead_mm: 142.0            # ghost pushed when the robot centre comes this close: sqrt((100 + 32.5)^2 + 50^2) =
                            # (sole front edge 100 mm (dribble.core.nao_model SOLE) + 65 mm ball radius)
                            # forward and the hip offset 50 mm sideways, the ball in front of one foot
scenes:
  scene1:                    # the 1-D ball-pushing layout: robot aligned behind the ball
    robot_x_mm: -300.0
    robot_y_mm: 0.0
    robot_theta_deg: 0.0
    ball_x_mm: 0.0
    ball_y_mm: 0.0
    timeout_s: 150.0
  scene2:                    # robot laterally offset, ball at the centre
    robot_x_mm: -1000.0
    robot_y_mm: -1000.0
    robot_theta_deg: 45.0
    ball_x_mm: 0.0
    ball_y_mm: 0.0
    timeout_s: 180.0
  scene3:                    # robot beside the ball, facing it: large initial phi (~57 deg), the hardest
    robot_x_mm: -1500.0
    robot_y_mm: 1200.0
    robot_theta_deg: -60.0
    ball_x_mm: -1000.0
    ball_y_mm: 300.0
    timeout_s: 240.0
