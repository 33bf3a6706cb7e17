# cli fixture: a YAML sequence where the mapping of sections belongs
- bearing
- ges
