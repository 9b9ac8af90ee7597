"""``python -m asildrive.cli``."""

from asildrive.cli import main

main()
