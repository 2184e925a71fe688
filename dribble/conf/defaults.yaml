# Default configuration: every key, with its default value. Overlays (robots/, locations/, scenarios/, --config)
# override individual keys; see dribble/settings.py for the search path. Units are in the key names.

loop:
  clock: lockstep            # lockstep (simulated time, deterministic) | realtime (wall clock, paced by the backend)
  cognition_hz: 30.0         # camera rate
  watchdog_timeout_ms: 200.0 # no request from cognition for this long -> motion ramps to a safe stand
  read_timeout_ms: 50.0      # backend read timeout (realtime)
  deadline_ms: 10.0          # motion compute budget per frame
  shutdown_timeout_ms: 3000.0
  timing_window: 100000

backend:
  name: memory
  memory:
    rate_hz: 100.0
    joint_time_constant_ms: 20.0
    angle_noise_std_rad: 0.0005
    seed: 0

motion:
  engine: stand              # stand | walk
  stand:
    max_joint_speed_rad_s: 1.0
    stiffness: 0.8
    settled_tolerance_rad: 0.01
