"""``python -m adapark``: the ``adapark`` command."""

import sys

from adapark.cli import main

sys.exit(main())
