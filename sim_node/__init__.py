"""The simulated vehicle: plant dynamics, scenario effects and the plant node."""
