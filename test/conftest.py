import os

# DDS stays on this machine in every test run, and each test session gets its own domain
# so that concurrent runs (a developer's and CI's) cannot hear each other.
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(60 + os.getpid() % 40))
