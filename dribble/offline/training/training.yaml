# Ball-pushing training (`dribble train`, the gymnasium environment): SARSA(lambda), the agent's period, the
# episode's endings, the evaluation and the baselines.
sarsa:                       # paper-reconstruction.md §5 [HIGH]: tabular SARSA(lambda), replacing traces
  alpha: 0.1
  gamma: 0.99
  lam: 0.9                   # lambda
  epsilon0: 0.2              # epsilon-greedy, decayed exponentially over the episodes
  decay: 10.0                # D: epsilon reaches 5 % of epsilon0 after N/D episodes (1-D code of S3: D = 10)
  q0: 0.0                    # initial Q
agent_period_ms: 200.0       # the agent acts every Ts = 0.2 s (the authors' 1-D emulation, §5 / §9c)
episode:                     # dribble/offline/training/pushing_task.py
  end_on_ball_out: false     # false: the paper's episode, which only the robot crossing the goal line ends (or a
                             # failure: robot or ball off the carpet, timeout, fall). true: the ball leaving the
                             # field ends it too, as a failure. Every failing ending gets the worst-case terminal
                             # reward (rewards.py), so losing the ball never pays. With true, the agent learns to
                             # crawl: a ball-out's penalty comes within tens of steps, a timeout's is discounted
                             # away (results/ball_pushing_kinematic_ball_out.md)
  jitter: true               # each episode starts from the scene jittered by its seed (scenes.yaml `jitter`)
evaluation:                  # after training, each run's greedy policy (epsilon 0, no learning) on held-out seeds
  episodes: 10               # per run; seeds run_seed*100000 + 50000 + j (training episodes use + e < 50000)
baselines:                   # constant-speed pushing controllers on the same seeds and starts (runner.py)
  constant_vx_mm_s: [20.0, 40.0, 60.0, 80.0, 100.0]   # the M1 action set
convergence:                 # report.py: the first episode from which both hold for every later window
  window: 5                  # episodes of the moving averages
  fitness_tolerance: 0.10    # moving-average F within 10 % of the final level (mean of the last 10 %)
  min_success: 0.90          # and the moving-average success rate at least this
