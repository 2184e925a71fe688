"""Fitting a robot calibration from match logs and tuning its behaviour adjustment (offline): what logs can
identify (`logdata`, `fitting`: walk speed scale, bias and latency per axis, ball deceleration, percept noise),
the fit's parameters (`fit_settings`, fit.yaml), the calibration logs' scripted excitation (`excitation`), the
nominal walk's measured response (`nominal_walk`, nominal_walk.yaml), `dribble calibrate` (`estimate`) and
`dribble tune-compensation` (`tune`)."""
