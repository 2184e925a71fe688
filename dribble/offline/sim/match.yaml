# `dribble sim match` (dribble/offline/sim/match.py): one robot of our team on the SPL 9 x 6 m field
# (--location spl_9x6, the default of the command), the referee's rules in dribble/offline/sim/referee.py.
# Sources: B-Human Code Release 2025 (github.com/bhuman/BHumanCodeRelease, commit 63279870): the simulator's
# automatic referee Src/Libs/SimulatedNao/GameController.cpp, Config/Locations/Default/fieldDimensions.cfg,
# Config/Scenarios/Default/setupPosesProvider.cfg; GameController3 v5.0.0 config/champions_cup/params.yaml.
start: {x_mm: -750.0, y_mm: 3000.0, theta_deg: -90.0}   # INITIAL: on the own half's touch line facing the field
                                                        # (setupPosesProvider.cfg: players at y 3000, x -3900..-750)
ball_start_x_mm: 0.0         # the centre mark
ball_start_y_mm: 0.0
goalkeeper: {x_mm: 4400.0, y_mm: 0.0, theta_deg: 180.0} # --opponents goalkeeper: in front of its goal line
gamecontroller_phase_ms: 7.0      # RECON: the GameController sends on its own clock, not in step with the robot's
                                  # camera frames (any phase; 7 ms puts each packet between two motion frames)
referee:
  goal_area_depth_mm: 600.0        # fieldDimensions.cfg: xPosOpponentGoalArea 3900 = goal line 4500 - 600
  goal_area_half_width_mm: 1100.0  # yPosLeftGoalArea 1100
  ready_settled_s: 2.0             # GameController.cpp: READY -> SET when no robot moved for 2 s
  settled_motion_mm: 5.0           # ... moving: a pose change of more than 5 mm
  settled_motion_deg: 2.865        # ... or 0.05 rad
  set_to_playing_s: 5.0            # GameController.cpp: SET -> PLAYING after 5 s
  fallen_tilt_deg: 45.0            # as the simulation sessions (dribble/offline/sim/session.py FALL_TILT_RAD)
  fallen_penalty_after_s: 10.0     # RECON: the referee calls a fallen robot that does not get up inactive
  penalty_s: 45.0                  # params.yaml: fallenInactive and leavingTheField 45 s
  penalty_increment_s: 10.0        # params.yaml: penaltyDurationIncrement 10 s (leavingTheField is incremental)
  pickup_delay_s: 2.0              # RECON: the assistant referee takes the robot to the re-entry position
  after_finished_s: 8.0            # FINISHED: the packet (<= 0.5 s), walk to a stand, sit down, release (~4 s)
                                   # (the run ends as soon as the robot has released its stiffness)
