"""What makes and runs decks and exports their results: packings, deck
variables, runs under MPI, (G, M) sweeps, published points, HDF5 files."""
