# Settings of the quick example (sourced by run.sh and by tests/decks/test_quick_example.py).
# Cyclic-melting regime with the paper preset of meltable_post.drivers.params (docs/shear-cell.md), in the
# paper's fully periodic cell: G = 1, M = 0.5, h/Delta = 0.1 (C1 x2.5, C2 x10, C3 x5 inside the
# cyclic region).
QUICK_SEED=3
QUICK_G=1
QUICK_M=0.5
QUICK_H_OVER_DELTA=0.1
# time step: 0.065 of the Hertz collision time (3.25 times the helper's 0.02, just below the pair style's
# warning at 0.2 of the Rayleigh time; docs/shear-cell.md, "Quick example")
QUICK_DT_FRACTION=${QUICK_DT_FRACTION:-0.065}
# 70 t_gamma: five slips at a recurrence of 11-14 t_gamma, the first never welded (no melt before it)
QUICK_NSTEPS=${QUICK_NSTEPS:-1120000}
QUICK_THERMO_EVERY=400
# one run, no restart files (the run of docs/shear-cell.md; -var restart_every of in.shear_cell)
QUICK_RESTART_EVERY=${QUICK_RESTART_EVERY:-0}
