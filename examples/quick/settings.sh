# Settings of the quick example (sourced by run.sh and by tests/decks/test_quick_example.py).
# Cyclic-melting regime with the paper preset of meltable_post.params (docs/shear-cell.md):
# G = 1, M = 0.5, h/Delta = 0.1 (C1 x2.5, C2 x10, C3 x5 inside the cyclic region).
QUICK_SEED=3
QUICK_G=1
QUICK_M=0.5
QUICK_H_OVER_DELTA=0.1
QUICK_H=6.6
QUICK_NSTEPS=${QUICK_NSTEPS:-1600000}
QUICK_THERMO_EVERY=1000
# one run, no restart files (the run of docs/shear-cell.md; -var restart_every of in.shear_cell)
QUICK_RESTART_EVERY=${QUICK_RESTART_EVERY:-0}
