# Dribble over the walk's speed range (issue 20): the alignment's limits from the walk's maxima
# (motion.walking.max_speed_*) and the pushing policy of the model M1-fast, trained over 20 mm/s .. the walk's forward
# maximum (behaviour/rl/mdp.yaml; results/fast_pushing.md). `dribble train --model M1-fast` needs this range too.
behaviour:
  speed_range: walk
dribbling:
  policy: m1fast_r1.npz
