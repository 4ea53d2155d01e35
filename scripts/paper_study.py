"""Reproduction of the paper's Section VI (``--help``; the study is :mod:`rotor_sim_ros.study`)."""

import sys

from rotor_sim_ros.study.cli import main

if __name__ == "__main__":
    sys.exit(main())
