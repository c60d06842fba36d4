"""Where the package's data files (config/) are: the ament share directory on a ROS
install (colcon), else the source tree beside this package (pip install -e, tests)."""
from __future__ import annotations

from pathlib import Path


def config_dir() -> Path:
    here = Path(__file__).resolve().parents[2] / "config"
    if here.is_dir():
        return here
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory("rmfc_ros")) / "config"
    except Exception:  # not on an ament index either: report the expected place
        return here
