"""Scenario sweeps: many labelled runs of a model, one bag and one index row per run (ROS-free).

* :mod:`.dotted` — factor paths (``model.unbalance[0].magnitude``) into the model, scenario and
  run data, and applying values along them;
* :mod:`.spec` — the sweep file (``format: rotor_sim_ros/sweep/1``), read and validated like
  model files;
* :mod:`.design` — the design points: a full grid, seeded random sampling or a Latin hypercube;
* :mod:`.runs` — one run's full inputs, its id (a hash of them), the plan of a sweep and the
  model and scenario of a run;
* :mod:`.index` — the runs index (Parquet) and the layout of the output directory;
* :mod:`.execute` — running the plan on Dask distributed (a local cluster or a scheduler),
  resuming, stopping cleanly;
* :mod:`.progress` — the progress line.

The run itself (one bag through the offline simulator) is the task the caller hands to
:func:`.execute.run_sweep`; ``rotor-sim sweep`` passes
:func:`rotor_sim_ros.tools.sweep_run.run_task`.  ``docs/sweep.md`` documents the file, the
index and the multi-host set-up.
"""
