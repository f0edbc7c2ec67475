"""``python -m rvcomp.cli``: the ``rvcomp`` command."""

import sys

from . import main

sys.exit(main())
