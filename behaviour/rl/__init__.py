"""Ball pushing learned with tabular SARSA(λ) (paper §2.3): MDP models M1/M2, rewards R1/R2, the learner, and the
interpolated greedy policy used on the robot (§3.2)."""
