"""TSK rule bases (YAML data) and the tuned parameter file of the alignment FLC; see behaviour/tsk.py."""
