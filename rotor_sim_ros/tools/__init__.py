"""Offline tools: the ``rotor-sim`` command line, MCAP bags and plots (``docs/offline.md``)."""
