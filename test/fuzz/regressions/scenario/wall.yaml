environment:
  walls:
    - point: [1, 0, 0]
      normal: [-1, 0, 0.5]
      stiffness_npm: 1e7
