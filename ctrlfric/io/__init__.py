"""Tables (CSV, DataFrames, notebook HTML), progress bars and the pickling of
python-control plants: the formats every layer above uses."""
