"""python -m saltpipe.verification.lammps: the cross-check from the command line."""
import sys

from . import main

sys.exit(main())
