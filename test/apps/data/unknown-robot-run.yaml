# A run file naming a robot that is not shipped (a typo of huang2025):
# `pkm run` names the closest one and lists the shipped robots (issue #16).
robot: huang2052
duration: 0.1
trajectory: {type: hold, pose: [0, 0, 0]}
controller: {type: pid}
