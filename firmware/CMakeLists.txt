# firmware: see README
