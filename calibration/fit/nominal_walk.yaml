# The nominal simulated walk's response to the calibration excitation (calibration/fit/fit.yaml):
# measured by `dribble calibrate nominal-walk` (calibration/fit/nominal_walk.py); do not edit.
# gain = achieved / requested, bias = achieved − gain·requested (mm/s, deg/s for vtheta), lag from
# request to motion; 95 % intervals by moving-block bootstrap over the pooled logs.
vx:
  gain: 1.03769
  gain_ci95:
  - 1.03201
  - 1.04627
  bias: 0.3174
  lag_ms: 205.01
  lag_ci95_ms:
  - 195.53
  - 217.26
  residual_rms: 5.2543
  n: 10475
vy:
  gain: 1.01376
  gain_ci95:
  - 0.97853
  - 1.03516
  bias: 1.6976
  lag_ms: 259.27
  lag_ci95_ms:
  - 210.58
  - 303.18
  residual_rms: 8.6932
  n: 10475
vtheta:
  gain: 0.97226
  gain_ci95:
  - 0.96627
  - 0.98124
  bias: 0.1291
  lag_ms: 225.6
  lag_ci95_ms:
  - 221.73
  - 231.19
  residual_rms: 1.3925
  n: 10475
provenance:
  command: dribble calibrate nominal-walk --out calibration/fit/nominal_walk.yaml
  revision: 600d4b6
  date: '2026-12-16T04:23:47+00:00'
  machine: vm (x86_64, 2 cores)
  seeds:
  - 101
  - 102
  - 103
  - 104
  - 105
  logs:
  - runs/nominal_walk/bdaf629d4302/nominal-101.mcap
  - runs/nominal_walk/bdaf629d4302/nominal-102.mcap
  - runs/nominal_walk/bdaf629d4302/nominal-103.mcap
  - runs/nominal_walk/bdaf629d4302/nominal-104.mcap
  - runs/nominal_walk/bdaf629d4302/nominal-105.mcap
  settings_digest: bdaf629d4302cebd54a5ca72120532f945e9f30787f60a1f2bc3668fd7743b40
