# cli fixture: Poisson ratio above 0.5 (line 3, column 18)
bearing:
  poisson_ratio: 0.62
