# cli fixture: a NaN viscosity (line 3, column 19)
lube:
  viscosity_Pa_s: .nan
