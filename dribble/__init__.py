"""Runtime framework of the NAO ball-dribbling stack: representations, configuration, the cognition/motion loop
and the `dribble` command line.

The leaf modules (`errors`, `representations`, `jsonrepr`, `config`) import nothing from the other project
packages, so every package may import them. `runtime`, `cli` and `bench` sit on top and may import anything.
"""

__version__ = "0.1.0"
