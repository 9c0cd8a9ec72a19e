#!/usr/bin/env python3
"""Trains one run of this directory: ``python training/train.py training/eta_ppo.json``.

The same as ``adapark train --config FILE [options]``; every option of ``adapark train``
(``--timesteps``, ``--seed``, ``--out``...) overrides the file's field of the same name.
"""

import sys

from adapark.cli import main

if __name__ == "__main__":
    sys.exit(main(["train", "--config", *sys.argv[1:]]))
