# cli fixture: a word where an integer belongs (line 3, column 17)
bearing:
  roller_count: twenty
