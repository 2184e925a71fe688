# How `dribble calibrate` fits a robot calibration from logs (schema: calibration/fit/fit_settings.py; the methods:
# calibration/fit/fitting.py). Offline only: no robot code reads it. Every number here is a choice of the fitting
# method, fixed before the recovery check of results/calibration.md was measured, not a physical parameter.

min_log_s: 3.0                 # a log needs this much ground truth (/sim/ground_truth)

walk:                          # speed scale, bias and latency per axis (fitting.walk_fits)
  window_s: 0.5                # achieved velocity = ground truth differentiated over this (one gait cycle, 2 steps)
  max_lag_s: 0.8               # lags searched 0 .. this (the nominal walk's own lag is 0.1-0.2 s)
  lag_step_s: 0.01             # lag grid (one motion frame); the best lag is refined by a parabola
  scale_grid: [0.5, 1.5, 0.02] # speed scales searched (from, to, step); refined by a parabola
  min_excitation_x_mm_s: 25.0  # an axis is identified only when its request varies at least this much (std)
  min_excitation_y_mm_s: 25.0
  min_excitation_theta_deg_s: 8.0
  min_walk_s: 3.0              # the logs request walking at least this long in all
  sideways_update_steps: 2     # the walk moves sideways only on the step of the foot on the side of motion (the
                               # other foot closes to the nominal separation: motion/step_planner.place_footstep),
                               # so a vy change shows once per 2 steps, by up to 2 steps' ramp

bootstrap:                     # 95 % intervals of the walk fit: moving-block bootstrap (seeded by --seed)
  block_s: 1.0                 # block length (longer than the walk's response to a speed change)
  samples: 100

ball:                          # free-roll deceleration (fitting.ball_deceleration): straight line v(t) per segment
  speed_mm_s: [200.0, 900.0]   # rolling freely: speed in this range ...
  min_robot_distance_mm: 300.0 # ... the ball this far from the robot ...
  min_segment_s: 0.3           # ... for at least this long

percept:                       # ball percept noise and latency (fitting.percept_fits)
  min_percepts: 30
  outlier_mads: 4.0            # normalised errors beyond 4 robust sigmas (the ball in the feet) are ignored
  latency_percentiles: [2.0, 98.0] # receipt delay: the first percentile is the latency, the spread up to the last

excitation:                    # the scripted walk of the calibration logs (calibration/fit/excitation.py):
                               # `dribble calibrate record` and `dribble calibrate nominal-walk`
  duration_s: 22.0
  robot_start_mm: [-2200.0, 0.0]   # facing the opponent goal (+x)
  ball_start_mm: [-1700.0, 0.0]    # 500 mm ahead of the robot ...
  ball_launch_speed_mm_s: 1000.0   # ... launched rolling away at the first frame (free-roll segments for the ball fit)
  schedule:                    # one axis at a time (the fit is per axis); steps up and down of different sizes,
                               # over the behaviour's range (behaviour.limits: vx <= 100, |vy| <= 40 mm/s,
                               # |vtheta| <= 40 deg/s) and beyond it into the walk's (300 / 190 mm/s, 120 deg/s)
    - {at_s: 0.0, mode: stand, vx_mm_s: 0.0, vy_mm_s: 0.0, vtheta_deg_s: 0.0}
    - {at_s: 0.8, mode: walk, vx_mm_s: 100.0, vy_mm_s: 0.0, vtheta_deg_s: 0.0}
    - {at_s: 3.0, mode: walk, vx_mm_s: 30.0, vy_mm_s: 0.0, vtheta_deg_s: 0.0}
    - {at_s: 4.5, mode: walk, vx_mm_s: 160.0, vy_mm_s: 0.0, vtheta_deg_s: 0.0}
    - {at_s: 7.0, mode: walk, vx_mm_s: 60.0, vy_mm_s: 0.0, vtheta_deg_s: 0.0}
    - {at_s: 8.5, mode: walk, vx_mm_s: 0.0, vy_mm_s: 80.0, vtheta_deg_s: 0.0}
    - {at_s: 10.5, mode: walk, vx_mm_s: 0.0, vy_mm_s: -50.0, vtheta_deg_s: 0.0}
    - {at_s: 12.5, mode: walk, vx_mm_s: 0.0, vy_mm_s: 140.0, vtheta_deg_s: 0.0}
    - {at_s: 14.5, mode: walk, vx_mm_s: 0.0, vy_mm_s: 0.0, vtheta_deg_s: 40.0}
    - {at_s: 16.5, mode: walk, vx_mm_s: 0.0, vy_mm_s: 0.0, vtheta_deg_s: -30.0}
    - {at_s: 18.5, mode: walk, vx_mm_s: 0.0, vy_mm_s: 0.0, vtheta_deg_s: 80.0}
    - {at_s: 20.5, mode: stand, vx_mm_s: 0.0, vy_mm_s: 0.0, vtheta_deg_s: 0.0}

acceptance:                    # the recovery check (tests/calibration, results/calibration.md section 1): fitted
                               # values of known perturbations within these of the truth
  speed_scale_rel: 0.10        # |fitted / true - 1|, per walk axis
  latency_ms: 20.0             # |fitted - true| of the request latency
  ball_noise_scale_rel: 0.10
  deceleration_rel: 0.10
  nominal_speed_scale_rel: 0.05  # a nominal log against the measured nominal walk: scale within 5 % of 1

nominal_walk:                  # the nominal simulated walk's response (used when `dribble calibrate` gets no
                               # --baseline logs), measured by `dribble calibrate nominal-walk`
  file: calibration/fit/nominal_walk.yaml
  seeds: [101, 102, 103, 104, 105]
