import os

# DDS stays on this machine in every test run (README "Network").
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
