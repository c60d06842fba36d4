# A preset (`--trajectory survey`): a lawn-mower survey at 1.5 m through minimum-snap
# polynomials, the nose turned along each leg.
kind: waypoints
points: [[0, 0, 1.5], [2, 0, 1.5], [2, 1, 1.5], [0, 1, 1.5], [0, 2, 1.5], [2, 2, 1.5]]
yaw: [0.0, 0.0, 1.5708, 3.1416, 1.5708, 0.0]
speed: 0.6
hold: 4.0
