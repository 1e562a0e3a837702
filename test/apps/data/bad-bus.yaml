# A bus description with two mistakes; pkm check reports the first (the drive list).
axes:
  - {node_id: 1, slider: 0, mode: csp}
