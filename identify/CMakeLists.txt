# identify library (filled below)
