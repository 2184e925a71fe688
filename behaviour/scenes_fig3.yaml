# The paper's Fig. 3 scenes, RECON coordinates (paper-reconstruction.md §7; the originals were not recovered).
# Field frame, target (3000, 0) mm.
doc: "Fig. 3 scenes (RECON)"
scenes:
  - {name: "scene 1", robot_x_mm: -300.0, robot_y_mm: 0.0, robot_theta_deg: 0.0, ball_x_mm: 0.0, ball_y_mm: 0.0}
  - {name: "scene 2", robot_x_mm: -1000.0, robot_y_mm: -1000.0, robot_theta_deg: 45.0, ball_x_mm: 0.0, ball_y_mm: 0.0}
  - {name: "scene 3", robot_x_mm: -1500.0, robot_y_mm: 1200.0, robot_theta_deg: -20.0, ball_x_mm: -500.0, ball_y_mm: 800.0}
