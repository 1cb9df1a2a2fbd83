# experiments: see README
