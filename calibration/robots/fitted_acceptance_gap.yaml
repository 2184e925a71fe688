# Fitted by `dribble calibrate` (calibration/fit/estimate.py); values relative to the reference
# simulator calibration. Keys not listed come from dribble/conf/defaults.yaml (section calibration).
calibration:
  calibration_of: fitted_acceptance_gap
  reference: calibration/sim/sim_default.yaml
  walk:
    speed_scale:
    - 0.8629
    - 0.9948
    - 0.9988
    speed_bias_x_mm_s: 0.198
    speed_bias_y_mm_s: 0.033
    speed_bias_theta_deg_s: 0.093
    request_latency_ms: 101.7
  percept:
    ball_noise_scale: 2.0125
    latency_ms: 0.0
  ball:
    deceleration_m_s2: 0.4998
  provenance:
    source: dribble calibrate at 5c0d98d on 2026-12-16T06:44:36+00:00 (relative to --baseline logs)
    logs:
    - runs/results/calibration/logs/acceptance_gap-11.mcap
    - runs/results/calibration/logs/acceptance_gap-12.mcap
    - 'baseline: runs/results/calibration/logs/nominal-11.mcap'
    - 'baseline: runs/results/calibration/logs/nominal-12.mcap'
    segments:
    - 'runs/results/calibration/logs/acceptance_gap-11.mcap: walk 0.79-20.48 s'
    - 'runs/results/calibration/logs/acceptance_gap-12.mcap: walk 0.79-20.48 s'
    - 'runs/results/calibration/logs/acceptance_gap-11.mcap: free roll 0.22-1.59 s'
    - 'runs/results/calibration/logs/acceptance_gap-12.mcap: free roll 0.22-1.59 s'
    - 'runs/results/calibration/logs/acceptance_gap-11.mcap: 387 ball percepts 0.04-15.00 s'
    - 'runs/results/calibration/logs/acceptance_gap-12.mcap: 403 ball percepts 0.00-15.10 s'
    fits:
    - walk.speed_scale[0] = 0.8629 (95 % CI 0.8518..0.8757, residual rms 5.24, n=4190)
    - walk.speed_bias_x_mm_s = 0.1976 (95 % CI -0.6913..1.139, residual rms 5.24, n=4190)
    - walk.latency_ms[vx] = 103.7 (95 % CI 80.44..125.5, residual rms 5.24, n=4190)
    - walk.speed_scale[1] = 0.9948 (95 % CI 0.9391..1.045, residual rms 8.78, n=4190)
    - walk.speed_bias_y_mm_s = 0.03263 (95 % CI -1.645..1.864, residual rms 8.78, n=4190)
    - walk.latency_ms[vy] = 101.3 (95 % CI 13.39..153.6, residual rms 8.78, n=4190)
    - walk.speed_scale[2] = 0.9988 (95 % CI 0.9878..1.009, residual rms 0.0257, n=4190)
    - walk.speed_bias_theta_deg_s = 0.09349 (95 % CI -0.1477..0.2707, residual rms 1.47, n=4190)
    - walk.latency_ms[vtheta] = 101.4 (95 % CI 94.5..113.3, residual rms 0.0257, n=4190)
    - walk.request_latency_ms = 101.7 (95 % CI 93.12..110.3, residual rms 5.91, n=12570)
    - ball.deceleration_m_s2 = 0.4998 (95 % CI 0.4989..0.5008, residual rms 0.00319, n=276)
    - percept.ball_noise_scale = 2.013 (95 % CI 1.942..2.083, residual rms 2.01, n=1580)
    - percept.latency_ms = 0 (95 % CI 0..10, residual rms 10, n=790)
    - 'percept.pose_noise_scale: not fitted'
    - 'joint_offsets_deg: not fitted'
    - 'foot_selector: not fitted (behaviour adjustment, set by hand)'
    - 'flc: not fitted (behaviour adjustment, tuned by dribble tune-compensation)'
