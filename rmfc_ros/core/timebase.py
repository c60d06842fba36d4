"""Sample times. Stamps are integer nanoseconds, t_k = k * round(Ts * 1e9) ns, and every
time in seconds is derived from them, so the headless loop and the ROS nodes (whose
stamps are integer ns) compute the same floats."""


def step_ns(k: int, Ts: float) -> int:
    return k * int(round(Ts * 1e9))


def step_time(k: int, Ts: float) -> float:
    return step_ns(k, Ts) * 1e-9


def n_samples(duration: float, Ts: float) -> int:
    """Samples of a flight of `duration` [s] at period Ts [s], both ends included: the
    plant publishes t_0 .. t_n, n = round(duration / Ts)."""
    return int(round(duration / Ts)) + 1
