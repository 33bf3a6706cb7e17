# cli fixture: 27 rollers of 8 mm do not fit on d_m = 65 mm (each value in range)
bearing:
  roller_count: 27
