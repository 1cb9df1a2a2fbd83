# fusion: see README
