# Parameters of the simulator and FFT nodes (docs/topics.md, docs/fft.md). SI units.
# Used by `make run` (python -m rotor_sim_ros.tools.bringup) and launch/rotor_sim.launch.py;
# `ros2 run rotor_sim_ros simulator --ros-args --params-file config/simulator.yaml` works too.
simulator:
  ros__parameters:
    # Model: a name in config/models or a file path; '' = the scenario's model if it names one,
    # else compressor8_tpb (the paper's compressor on its tilting-pad bearings).
    model: ''

    scenario: residual_unbalance # name in config/scenarios or a file path; '' = no scenario
    method: rosw                 # rosw (fast: Craig-Bampton + Rosenbrock-W) | rk4 (paper, slow)
    dt: 0.0                      # integrator step, s; 0 = the method's default (rosw 1/6400 s)
    tolerance: 0.001             # rosw's error tolerance per step, fraction of film clearance
    sample_rate: 25600.0         # output sample rate, Hz (uniform; must pass 2X of the speed)
    samples_per_rev: 0           # > 0: synchronous sampling, samples per revolution (>= 5)
    chunk_duration: 0.05         # sim time per published chunk, s (0.005 ... 1.0)
    real_time_factor: 1.0        # target sim time / wall time; 0 = as fast as possible (live)
    qos_depth: 50                # history depth of the reliable data publishers
    seed: 0                      # seed of the probe noise
    speed_rate: 100.0            # ramp rate of speed changes made with `speed`, rad/s² (live)
    start_paused: false          # true: wait for ~/resume before the first chunk
    wait_for_subscribers: 0      # hold the first chunk until N subscriptions match `probes`
    # Also live, defaulting to the model's and scenario's values (set them only to override):
    #   speed: target shaft speed, rad/s
    #   unbalance_magnitudes: kg·m, one per node of unbalance_nodes (read-only, reported)
    #   unbalance_phases_deg: degrees, one per node of unbalance_nodes
fft:
  ros__parameters:
    lines: 800                   # spectral lines from DC to fmax
    fmax: 1000.0                 # upper frequency of the spectra, Hz
    window: hann                 # hann | flattop | rectangular
    overlap: 0.5                 # fraction of a block shared with the next
    averaging: none              # none | linear | exponential | peak_hold
    averages: 8                  # spectra per linear/exponential average
    scaling: peak_to_peak        # amplitude scaling on the wire (metres): peak | peak_to_peak | rms
    orders: [0.5, 1.0, 2.0]      # orders of running speed for vectors and orbits
    alarm_limit: 0.0             # direct pk-pk alarm limit, m; 0 = API 617 at running speed
    danger_limit: 0.0            # direct pk-pk danger limit, m; 0 = 1.5 x the alarm limit
    diagnostic_period: 1.0       # period of /diagnostics, s
    qos_depth: 50                # history depth of the probes/keyphasor subscriptions
