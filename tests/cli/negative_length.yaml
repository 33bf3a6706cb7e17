# cli fixture: a negative roller length (line 3, column 31)
bearing:
  roller_effective_length_mm: -7.35
