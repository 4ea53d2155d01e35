"""The physics core of rotor_sim_ros: plain Python, numpy, scipy and numba, no ROS.

=====================  ==========================================================================
module                 responsibility
=====================  ==========================================================================
``shaft``              Timoshenko shaft element and rigid disk matrices (paper Sec. III)
``rotor``              assembly of the linear rotor ``M, K, C, G`` and gravity load
``turbulence``         Ng–Pan–Elrod coefficients, eqs (1a)–(1.3)
``film``               FE solution of the reduced Reynolds equation, eqs (5)/(A4), cavitation
``tilting_pad``        tilting-pad film thickness, pressure, pad forces, eqs (7)–(13)
``squeeze_film``       squeeze-film damper, Appendix A
``model``              plain data of a machine model
``schema``             YAML reading and field checks shared by the file readers
``modelfile``          YAML model files, validated on load
``supportfile``        the ``supports`` of a model file (bearings, pads, dampers)
``scenario``           plain data of a run (scenario, events) and its checks against a model
``scenariofile``       YAML scenario files, validated on load
``reduction``          full and Craig–Bampton structural bases
``system``             assembly of eq (23) into arrays for the kernels
``dynamics``           the compiled right-hand side of eq (23)
``equilibrium``        static equilibrium under gravity (initial state)
``integrators``        fixed-step RK4 (paper) and the Rosenbrock-W fast method
``speed``              the speed profile: ramps, rotor angle (SpeedSegment, speed_at)
``simulation``         chunked driver: events, speed and unbalance control, outputs
``run_config``         run settings: defaults, ranges, anti-alias and memory checks
``controls``           the live controls (unbalance per node, target speed) and their checks
``pacing``             wall-clock pacing of the chunks, achieved real-time factor
``run``                the run loop's state shared by the node and the CLI: chunks, status
``worker``             the thread that owns a live run: pacing, commands between chunks
``resample``           streaming anti-alias resampling to the output rate
``linearize``          bearing coefficients, natural frequencies and log decrements
``failures``           contact and numerical-failure events
=====================  ==========================================================================
"""
