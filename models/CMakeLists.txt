# models: see README
