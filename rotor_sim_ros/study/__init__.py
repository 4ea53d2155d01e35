"""The paper study: the paper's Section VI reproduced with the reconstructed compressor.

An offline tool on the ROS-free core (``python scripts/paper_study.py``, see
:mod:`rotor_sim_ros.study.cli`).  Everything is SI inside; the report and figures use µm,
mrad, N, Hz.  Nodes are 0-based (paper node - 1).

=====================  =========================================================================
module                 role
=====================  =========================================================================
``variants``           model and scenario variants (pads, bearing options, preload, unbalance,
                       event time) and the shipped cases with every node recorded
``cases``              CASE 1 and CASE 2, their variant lists and the figure variants
``runs``               one run: statistics of the whole run, a resampled window, the raw tail
``contact``            eq (7) film along a pad, where the film closed and how
``analysis``           0-pk spectra, running-speed orders, settling per revolution
``figures``            orbits, spectra, histories, step convergence and settling figures
``contact_figure``     the touching bearing's pads from the step to the contact
``report``             the study's run cache, report lines and tables, figures written
``contact_study``      parts ``case1``, ``case2``, ``steps*``, ``variants*``, ``checks*``
``through_case1``      part ``through1``: CASE 1 figures from the paper-exact case and a variant
``through_case2``      part ``through2``: CASE 2 figures from the variants that run through
``cli``                the command line (:func:`~rotor_sim_ros.study.cli.main`)
=====================  =========================================================================
"""
