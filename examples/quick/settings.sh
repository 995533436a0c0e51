# Settings of the quick example (sourced by run.sh and by tests/decks/test_quick_example.py).
# Cyclic-melting regime with the paper preset of meltable_post.params (docs/shear-cell.md):
# G = 1, M = 0.5, h/Delta = 0.1 (C1 x2.5, C2 x10, C3 x5 inside the cyclic region).
QUICK_SEED=3
QUICK_G=1
QUICK_M=0.5
QUICK_H_OVER_DELTA=0.1
QUICK_H=6.6
# time step: 0.05 of the Hertz collision time (2.5 times the helper's 0.02; under 2 minutes on 2 cores,
# the same cycles, the ledger's first-order mismatch -6.3 % instead of -2.8 %: docs/shear-cell.md)
QUICK_DT_FRACTION=${QUICK_DT_FRACTION:-0.05}
QUICK_NSTEPS=${QUICK_NSTEPS:-640000}
QUICK_THERMO_EVERY=400
# one run, no restart files (the run of docs/shear-cell.md; -var restart_every of in.shear_cell)
QUICK_RESTART_EVERY=${QUICK_RESTART_EVERY:-0}
