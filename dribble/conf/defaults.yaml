# Default configuration: every key, with its default value. Overlays (calibration/robots/, dribble/conf/locations/,
# dribble/conf/scenarios/, --config) override individual keys; see dribble/robot/configuration.py for the search
# path. Units are in the key names.

loop:
  clock: lockstep            # lockstep (simulated time, deterministic) | realtime (wall clock, paced by the backend)
  cognition_hz: 30.0         # camera rate
  watchdog_timeout_ms: 200.0 # no request from cognition for this long -> motion ramps to a safe stand
  read_timeout_ms: 50.0      # backend read timeout (realtime)
  deadline_ms: 10.0          # motion compute budget per frame
  shutdown_timeout_ms: 8000.0 # longest stop: walk to a stand (< 2 s), sit down (~2.5 s), release stiffness (1 s)
  timing_window: 100000
  realtime:                  # realtime runs only (dribble/robot/loop/realtime.py); measured: dribble bench lola --load
    gc: freeze               # freeze the start-up objects: no full collection walks them during the run
    gil_switch_interval_ms: 0.5  # cognition yields the interpreter to a waiting motion frame within 0.5 ms
    motion_priority: 0       # SCHED_FIFO priority of the motion thread; 0 = off (needs CAP_SYS_NICE)
    motion_cpu: -1           # pin the motion thread to this CPU; -1 = any

safety:                      # every command and every frame, every backend (hal/command_guard.py, hal/sensor_gate.py)
  guard:
    joint_speed_fraction: 1.0  # a command moves a joint at most its maximum speed (nao-facts.md §3.4)
    stiffness_ramp_ms: 500.0   # stiffness 0 -> 1 in no less than 0.5 s (at start, after a release or a cap)
  plausible:                 # a frame outside these is a bad frame
    joint_angle_margin_rad: 0.2
    gyroscope_max_rad_s: 20.0      # RECON: ~1150 deg/s, beyond any body rate of a walking or falling NAO
    accelerometer_max_mm_s2: 160000.0  # RECON: 16 g
    temperature_range_c: [-20.0, 120.0]  # RECON: motor boards cut power near 80 degC
    current_max_a: 10.0            # RECON
    fsr_max_n: 250.0               # RECON: ~4.5x the robot's weight on one sensor
    torso_angle_max_rad: 3.2       # beyond pi: not an angle
  lifecycle:                 # dribble/robot/loop/tasks.py MotionTask
    stop_posture: rest       # rest: sit down in the crouch, release stiffness | stand
    robot_lost_ms: 1000.0    # reads failing this long: sit down and release stiffness, get up when frames return
    rest_joint_speed_rad_s: 0.6
    release_ms: 1000.0

ball:                        # the ball played with: ONE definition for the simulator, the simulated camera, the world
                             # model and head control (dribble/core/ball.py; sources in sim_backend/README.md)
  profile: orange_65mm       # orange_65mm (the paper's 2010-2015 SPL ball) | spl_100mm (today's SPL ball)
  profiles:
    orange_65mm:
      description: orange street-hockey ball of the 2010-2015 SPL (the paper's ball)
      diameter_mm: 65.0      # B-Human coderelease2013-2015 fieldDimensions.cfg ballRadius 32.5; Webots Ball proto
      mass_g: 55.0           # B-Human SimRobot Ball2010SPL.rsi2 (SphereMass 0.055); Webots Ball proto mass 0.055
      inertia_factor: 0.6    # RECON: hollow plastic ball, 55 g in a 3-4.5 mm wall -> k 0.58-0.61 (solid: 0.4)
      rolling_deceleration_m_s2: 0.30  # B-Human coderelease2015 fieldDimensions.cfg ballFriction -0.3 m/s^2
      carpet_friction: 0.5   # RECON: hard plastic on SPL needle-felt carpet
      carpet_restitution: 0.4 # RECON: a low-bounce ("warm weather") street-hockey ball, damped by the carpet
      foot_friction: 0.5     # RECON: plastic on the NAO's plastic toe cap
      foot_restitution: 0.5  # RECON: low-bounce ball against the hard toe cap
    spl_100mm:
      description: black-and-white foam ball of the SPL since 2016
      diameter_mm: 100.0     # B-Human ballSpecification.cfg radius 50 (coderelease2017-2025)
      mass_g: 45.0           # B-Human SimRobot Ball2016SPL.rsi2/.rsi3 (SphereMass 0.045); Webots SPLBall proto 0.044
      inertia_factor: 0.4    # RECON: homogeneous foam sphere
      rolling_deceleration_m_s2: 0.30  # B-Human ballSpecification.cfg friction -0.30 m/s^2 (2022-2025; -0.35 2017-2021)
      carpet_friction: 0.3   # B-Human SimRobot Ball2016SPL.rsi3: Friction with fieldCarpet 0.3 (a simulator value)
      carpet_restitution: 0.3 # RECON: soft foam on carpet bounces little
      foot_friction: 0.5     # RECON: foam on plastic
      foot_restitution: 0.4  # RECON: soft foam against the hard toe cap

backend:
  name: memory
  memory:
    rate_hz: 100.0
    joint_time_constant_ms: 20.0
    angle_noise_std_rad: 0.0005
    seed: 0
  pybullet:                  # the simulated NAO (sim_backend; physics choice measured in sim_backend/README.md)
    rate_hz: 100.0
    substeps: 1                # physics dt = 1 / (rate_hz * substeps) = 1/100 s (table in sim_backend/README.md)
    solver_iterations: 50
    motor_gain_per_s: 50.0     # kp = K * dt (0.5, as 1/200 s with K = 100)
    contact_breaking_threshold_mm: 2.0
    leg_torque_nm: 3.3         # motor force at stiffness 1
    upper_body_torque_nm: 2.0
    calibration_file: calibration/sim/sim_default.yaml
    seed: 0
    gui: false
    scene:                     # field frame, mm / deg
      robot_x_mm: -2000.0
      robot_y_mm: 0.0
      robot_theta_deg: 0.0
      ball_x_mm: -1500.0
      ball_y_mm: 0.0
      randomise_xy_mm: 0.0
      randomise_theta_deg: 0.0
  lola:                      # NAO V6 LoLA client (hal/lola_backend.py; protocol facts in nao-facts.md section 2)
    socket_path: /tmp/robocup
    rate_hz: 83.333            # one frame per 12 ms
    max_frame_bytes: 2048      # LoLA's sensor frame is 896 B
    frame_gap_ms: 3.0          # partial frame + this much silence = truncated frame
    connect_timeout_ms: 5000.0
    reconnect_initial_ms: 50.0
    reconnect_max_ms: 2000.0
    silence_reconnect_ms: 1000.0
    fsr_rear_order: left_right # unresolved: nao_lola left_right, Webots emulator right_left
    battery_charge_index: 0    # B-Human ordering (nao_lola swaps current and status)
    battery_status_index: 1
    battery_current_index: 2
    battery_temperature_index: 3
    accelerometer_sign: [-1.0, -1.0, -1.0]   # as B-Human; upright robot must read +9807 mm/s^2 on z
    gyroscope_sign: [1.0, 1.0, 1.0]
    safety:
      fall_angle_deg: 45.0
      upright_angle_deg: 20.0
      recover_ms: 1000.0
      fall_stiffness: 0.1
      critical_temperature_c: 75.0
      temperature_hysteresis_c: 5.0
      hot_joint_stiffness: 0.3
      battery_low: 0.1
  percept_socket:            # perception -> this process: one JSON object per Unix datagram (hal/percept_socket.py)
    socket_path: /tmp/dribble-percepts
    max_datagram_bytes: 4096
    max_age_ms: 500.0
    max_future_ms: 50.0
    max_per_poll: 64
    socket_mode: "0600"        # only this user may send percepts; "0660": also the user's group
  can:                       # joint controllers on a CAN bus (hal/can_backend.py; frames hal/nao_joints.dbc, v1)
    interface: socketcan       # python-can interface: socketcan on hardware, virtual in tests
    channel: can0
    bitrate: 1000000           # 43 frames per cycle: ~47 % bus load at 100 Hz (57 % worst-case stuffing)
    rate_hz: 100.0
    feedback_timeout_ms: 8.0   # incomplete feedback after this long -> timeout -> safe stand
    max_error_frames: 3        # per cycle; a bus-off error frame fails at once

motion:
  engine: stand              # stand | walk
  stand:
    max_joint_speed_rad_s: 1.0
    stiffness: 0.8
    settled_tolerance_rad: 0.01
  walking:                   # omnidirectional walk (motion/walking_engine.py); start values from the pybullet trial
    step_period_ms: 250.0
    hip_height_mm: 230.0       # sole to hip joints
    foot_separation_mm: 100.0
    foot_lift_mm: 15.0         # 12 dragged the outer foot at 200 mm/s sideways (1 of 6 seeds); B-Human 13
    swing_delay_phase: 0.1     # the foot lifts for 25 ms before it moves: no twist of a still-loaded foot
    swing_tilt_compensation: 0.5 # level the swing sole by half the measured torso tilt
    swing_tilt_ramp_phase: 0.2
    swing_turn_blend: 0.25     # peak HipYawPitch rate (0.75 + 0.25 pi/2) / 0.9 = 1.27x the mean: 120 deg/s fits
    torso_offset_x_mm: -6.0    # hip centre = planned CoM + this (x)
    torso_pitch_deg: 0.0
    lipm_height_mm: 265.0      # LIPM zc (Tc = sqrt(zc/g) = 0.164 s)
    sway_gain: 1.3
    start_sway_steps: 2
    stop_sway_steps: 2
    max_speed_forward_mm_s: 300.0   # the walk's maxima (read by the behaviour); measured in
    max_speed_backward_mm_s: 200.0  # results/sim_walk_trials.md
    max_speed_side_mm_s: 190.0     # 200 needs more ankle roll than the joint allows (IK clamps)
    max_speed_turn_deg_s: 120.0
    accel_x_mm_s_per_step: 50.0    # 0 -> 300 mm/s in 6 steps (B-Human: 75)
    decel_x_mm_s_per_step: 100.0
    accel_y_mm_s_per_step: 40.0
    decel_y_mm_s_per_step: 80.0    # faster stops: worst-case stop from full speed < 2 s (shutdown budget 3 s)
    accel_theta_deg_s_per_step: 30.0
    decel_theta_deg_s_per_step: 60.0
    ankle_roll_gyro_gain: 0.1  # rad per rad/s, support ankle
    ankle_pitch_gyro_gain: 0.05 # sagittal damping: without it turning above ~100 deg/s rocks and falls
    gyro_lowpass_alpha: 0.3
    step_adjust_gain_x: 1.0        # capture-point step adjustment (motion/balance.py)
    step_adjust_gain_y: 1.0
    step_adjust_deadband_x_mm: 20.0
    step_adjust_deadband_y_mm: 40.0
    step_adjust_max_x_mm: 80.0
    step_adjust_max_y_mm: 60.0
    step_adjust_min_separation_mm: 80.0
    step_adjust_lock_phase: 0.8
    fsr_support_switch: false
    fsr_switch_min_phase: 0.75
    fsr_switch_max_phase: 1.5
    fsr_switch_weight_fraction: 0.6
    fsr_min_total_n: 5.0
    hyp_blend_ratio: 0.5
    joint_speed_margin: 0.95
    stand_transition_speed_rad_s: 1.0
    max_frame_dt_ms: 50.0
    leg_stiffness: 1.0
    arm_stiffness: 0.6
    head_stiffness: 0.6

cognition:                   # which cognition runs (behaviour/cognition_settings.py)
  provider: dribbling        # dribbling (the paper's behaviour) | look_around (stand, sweep the head) | match (the
                             # dribbling behaviour obeying the SPL GameController: section match, client gamecontroller)
  percepts: backend          # backend (the simulator's camera) | socket (backend.percept_socket) | none
  look_around:
    amplitude_deg: 45.0
    period_s: 6.0
    pitch_deg: 11.5

field:                       # the field in use (dribble/core/field.py); --location spl_9x6: the SPL 9 x 6 m field
  name: paper_6x4            # the paper's 6 x 4 m field (Fig. 3; SPL 2013/14)
  length_mm: 6000.0          # goal lines at x = +-3000
  width_mm: 4000.0           # touch lines at y = +-2000
  border_mm: 500.0
  line_width_mm: 50.0
  centre_circle_diameter_mm: 1200.0
  goal_post_diameter_mm: 100.0
  goal_post_centre_y_mm: 800.0  # 1500 mm between the post centres, 1400 mm clear (nao-facts.md §5)
  goal_height_mm: 800.0
  goal_depth_mm: 500.0

gamecontroller:              # SPL GameController client (hal/gamecontroller.py; wire format hal/gamecontroller_protocol.py)
  team_number: 0             # set to your team's number (GameController3 config/teams.yaml; 0 = Invisibles)
  player_number: 2           # jersey number, 1..20
  bind_address: 0.0.0.0      # games: all interfaces (the GameController broadcasts); tests overlay 127.0.0.1
  data_port: 3838            # GAMECONTROLLER_DATA_PORT (RoboCupGameControlData.h, GC3 v5.0.0)
  return_port: 3939          # GAMECONTROLLER_RETURN_PORT
  return_rate_hz: 1.0        # GC3 README: robots send 0.5..2 Hz; 1 Hz keeps the GC's "good" status (<= 2 s) after one lost packet
  timeout_ms: 2000.0         # 4 missed packets at 2 Hz -> GameController lost
  max_packet_bytes: 512      # a valid RoboCupGameControlData has 118 B
  max_per_poll: 16
  fake:                      # dribble fake-gamecontroller (loopback only)
    send_rate_hz: 2.0        # GC3 README: control messages at 2 Hz

match:                       # the game states in the behaviour (behaviour/game_states.py, cognition.provider: match)
  without_gamecontroller: stand  # no valid packet for gamecontroller.timeout_ms: stand as in INITIAL | play (tests)
  fallen_angle_deg: 45.0     # torso roll/pitch beyond this: fallen (as backend.lola.safety.fall_angle_deg)
  ready:                     # READY: where to walk (field frame, x towards the opponent goal)
    our_kick_off: {x_mm: -300.0, y_mm: 0.0, theta_deg: 0.0}    # behind the ball at the centre mark (the kicking
                                                                # team may be inside the centre circle, own half)
    their_kick_off: {x_mm: -1000.0, y_mm: 0.0, theta_deg: 0.0} # outside the centre circle (r 600 paper / 750 SPL)
  walk:                      # walking to the kick-off position (behaviour/walk_to_pose.py)
    vx_max_mm_s: 180.0       # walk trials at 1c5a88e (results/sim_walk_trials.md): omnidirectional 180 mm/s forward,
    vx_back_mm_s: 120.0      # 120 backward, 95 sideways, 60 deg/s turning: 0 falls in 20 trials each
    vy_max_mm_s: 95.0
    vtheta_max_deg_s: 60.0
    k_xy_per_s: 1.0
    k_theta_per_s: 1.5
    turn_first_deg: 45.0
    near_mm: 400.0
    arrive_mm: 100.0
    arrive_deg: 10.0
    leave_mm: 300.0
  reentry:                   # the re-entry position after a penalty: B-Human Code Release 2025 fieldDimensions.cfg
    own_penalty_mark_from_goal_line_mm: 1300.0  # xPosReturnFromPenalty = xPosOwnPenaltyMark (4500 - 3200)
    beyond_touchline_mm: 500.0                  # yPosLeftReturnFromPenalty 3500 = touch line 3000 + 500
    std_xy_mm: 300.0         # RECON: how well a robot is placed there
    std_theta_deg: 15.0      # RECON
  restrictions:
    ball_moved_mm: 150.0     # RECON: their kick-off / set play over once the ball moved this far (beyond the
                             # ball model's noise at the kick-off distance; the packet cannot tell)
    keep_away_mm: 750.0      # B-Human Code Release 2025 SimulatedNao GameController: defenders within 750 mm of
                             # the ball 10 s into a set play are penalised
    keep_away_release_mm: 850.0  # ... stepping away until this far (hysteresis)
    keep_away_speed_mm_s: 60.0
  search:                    # PLAYING, ball lost: walk to where it was last seen (field frame), then search there
    walk_after_s: 3.0        # (the dribbling behaviour's search: stop, sweep the head, turn)
    near_mm: 1000.0

behaviour:                   # the dribbling behaviour (behaviour/behaviour_settings.py)
  controller: flc            # alignment controller: linear (Eq. 1) | flc (TSK, Tables 1-2)
  flc_parameters: tuned.yaml # in behaviour/flc/ (written by `dribble tune-flc`); none = untuned rule-base values
  aim_depth_mm: 500.0        # aim point this far behind the goal centre: at the line the direction stays defined
  speed_range: paper         # paper: the limits below (the paper's 2014 walk); walk: the walk's maxima
                             # (motion.walking.max_speed_forward/side/turn) replace vx_max, vy_max, vtheta_max.
                             # A policy of a fast model (M1-fast) needs walk (ConfigError otherwise; scenario
                             # fast-walk). Kept paper by results/fast_pushing.md (section 5)
  limits:                    # controller output saturation (paper-reconstruction.md §2 [MED])
    vx_min_mm_s: 0.0         # V_offset (RECON)
    vx_max_mm_s: 100.0
    vy_max_mm_s: 40.0
    vtheta_max_deg_s: 40.0
  linear:                    # Eq. (1) fixed gains: the authors' AAAI-era FLC_dribbling.m (§2 [MED])
    k_rho_per_s: 3.6
    k_phi_y_mm_s_per_deg: 10.0
    k_gamma_per_s: 1.0
    k_phi_theta_per_s: 0.4
  foot_selector:             # Eqs. (3)-(5)
    shift_mm: 50.0           # S_amp (RECON ~ 50 mm: NAO hip y-offset / sole origin to outer edge)
    use_foot_geometry: false # true: S_amp from dribble.core.nao_model SOLE + HIP_OFFSET_Y (55.6 mm); the FLC was tuned with 50
    hysteresis_deg: 12.0     # h (RECON 10-15 deg)
    switch_distance_mm: 400.0 # rho_fs (RECON 300-500 mm)
    initial_foot: left
  ball_filter:
    process_accel_std_mm_s2: 500.0
    odometry_std_fraction: 0.1
    initial_velocity_std_mm_s: 500.0
    max_age_s: 3.0
    max_velocity_mm_s: 3000.0
  pose_filter:
    odometry_std_fraction: 0.1
    odometry_theta_std_per_rad: 0.1
    min_std_xy_mm: 1.0
    min_std_theta_deg: 0.1
  head:
    camera_height_mm: 480.0  # RECON: walking hip height ~235 + hip-to-neck 211.5 + head ~35
    camera_tilt_deg: 39.7    # lower camera (BH V6)
    max_speed_deg_s: 180.0
    lost_after_s: 1.0
    sweep_amplitude_deg: 90.0
    sweep_period_s: 4.0
    sweep_pitch_deg: 15.0
  latency_lookahead_ms: 0.0  # extra walk request latency looked ahead (set by compensation); 0 = off

dribbling:                   # the dribbling behaviour (behaviour/dribbling_settings.py)
  mode: full                 # full: FLC alignment + RL pushing | push_only: the 1-D training task (Fig. 1b)
  pushing: policy            # vx inside the pushing zone: policy (the learned `policy`) | constant (constant_vx_mm_s)
                             # | linear (Eq. 1 vx = K_rho rho, behaviour.linear) | flc (the alignment controller's vx)
  policy: m1_r1.npz          # in behaviour/rl/policies/ (trained by `dribble train`)
  policy_interpolation: visited  # visited: interpolate over visited states, greedy among tried actions (deviation,
                             # behaviour/rl/policy.py) | argmax: plain argmax of every state's Q row (the paper)
  constant_vx_mm_s: 100.0    # the constant pushing controller's vx (a baseline)
  zone:                      # pushing zone: the 1-D assumption holds (paper §3.2); enter < exit (hysteresis)
    enter_phi_deg: 15.0
    enter_gamma_deg: 15.0
    enter_rho_mm: 500.0      # M1's state range is rho 0-500 mm
    exit_phi_deg: 30.0
    exit_gamma_deg: 30.0
    exit_rho_mm: 700.0
  search:
    turn_after_s: 2.0
    turn_speed_deg_s: 30.0

sim_gap:                     # the simulator playing a physical robot (calibration/play/gap_engine.py); off by default
  enabled: false
  walk_speed_scale: [1.0, 1.0, 1.0]
  request_latency_ms: 0.0

calibration:                 # the robot calibration (calibration/schema.py): the nominal robot, identical to the
                             # reference simulator; calibration/robots/<name>.yaml (--robot NAME) overrides what was
                             # measured on one robot
  calibration_of: nominal
  reference: calibration/sim/sim_default.yaml
  walk:
    speed_scale: [1.0, 1.0, 1.0]   # achieved / requested (relative to the nominal simulated walk), vx vy vtheta
    speed_bias_x_mm_s: 0.0
    speed_bias_y_mm_s: 0.0
    speed_bias_theta_deg_s: 0.0
    request_latency_ms: 0.0        # extra delay from request to motion
  joint_offsets_deg: {}            # joint name -> zero offset (deg); carried for the motion side, not played
  foot_selector:
    shift_offset_mm: 0.0
    hysteresis_offset_deg: 0.0
  flc:
    vy_gain_scale: 1.0
    vtheta_gain_scale: 1.0
  percept:
    ball_noise_scale: 1.0
    pose_noise_scale: 1.0
    latency_ms: 0.0
  ball:
    deceleration_m_s2: null        # m/s^2 on the robot's carpet; null: the ball profile's (ball.profiles, the
                                   # reference carpet of sim_default.yaml)
  provenance:
    source: nominal defaults
    logs: []
    segments: []
    fits: []

compensation:                # the behaviour compensating the calibration (calibration/compensation.py)
  enabled: true              # no effect for the nominal robot above
  latency_lookahead: true    # look ahead over the calibration's walk request latency (behaviour/latency_prediction.py)

bundle:                      # deploy bundles (dribble/robot/bundle; deploy/README.md)
  trusted_keys_file: ""      # OpenSSH ed25519 public key lines; "" = none: robot backends (lola, can) refuse every
                             # bundle, the simulator accepts unsigned ones. The robot's conf/robot.yaml sets it.
