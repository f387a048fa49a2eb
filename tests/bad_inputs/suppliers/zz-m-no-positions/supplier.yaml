manufacturer: Nothing
positions: {}
