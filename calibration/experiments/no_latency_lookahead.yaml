# Settings overlay (--config) of the calibration study's ablation (results/calibration.md): the behaviour
# compensates the robot calibration of --robot (e.g. --robot fitted_acceptance_gap) without looking ahead over its
# request latency (speed scale and bias, foot selector, ball filter and FLC gains compensated only).
# A robot calibration is compensated by selecting it: `--robot NAME` (calibration/robots/NAME.yaml) or
# `--config FILE` with a calibration file; `compensation.enabled` (dribble/conf/defaults.yaml) is on by default.
compensation:
  latency_lookahead: false
