import sys

from dribble.cli import main

sys.exit(main())
