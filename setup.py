"""ament_python / setuptools build of rotor_sim_ros."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "rotor_sim_ros"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/launch", glob("launch/*.py")),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/config/models", glob("config/models/*.yaml")),
        (f"share/{PACKAGE}/config/scenarios", glob("config/scenarios/*.yaml")),
        (f"share/{PACKAGE}/config/sweeps", glob("config/sweeps/*.yaml")),
    ],
    package_data={PACKAGE: ["data/*.yaml", "data/*/*.yaml", "nodes/*.xml"]},
    include_package_data=True,
    install_requires=["setuptools", "numpy", "scipy", "numba", "PyYAML", "dask[distributed]",
                      "pyarrow"],
    zip_safe=False,
    maintainer="rotor_sim_ros maintainers",
    maintainer_email="maintainers@rotor-sim-ros.org",
    description="Simulated machinery vibration for ROS 2 (rotor on tilting-pad bearings and "
                "squeeze-film dampers).",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            f"simulator = {PACKAGE}.nodes.launcher:simulator",
            f"fft = {PACKAGE}.nodes.launcher:fft",
            f"status = {PACKAGE}.nodes.launcher:status",
            f"rotor-sim = {PACKAGE}.tools.cli:main",
        ],
    },
)
