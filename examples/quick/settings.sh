# Settings of the quick example (sourced by run.sh and by tests/decks/test_quick_example.py).
# Cyclic-melting regime (docs/shear-cell.md): G = 1, M = 0.8, h/Delta = 0.3,
# latent heat three times c_p dtheta_m, melting limited to the outer half
# radius; bonds (Eq. 3 branch) break in tension at sigma_U = 1 % of E.
QUICK_SEED=3
QUICK_G=1
QUICK_M=0.8
QUICK_H_OVER_DELTA=0.3
QUICK_H=6.6
QUICK_LATENT_FACTOR=3
QUICK_MAX_MELT_DEPTH=0.5
QUICK_NSTEPS=${QUICK_NSTEPS:-700000}
QUICK_THERMO_EVERY=1000
