"""NAO motion: the robot model as data, kinematics, inverse kinematics and the walking engine.

Runs on the robot: depends on numpy and the core `dribble` leaf modules only (never on the simulator).
"""
