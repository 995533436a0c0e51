"""Oedometric modulus of the prepared gouge from the staircase of in.modulus (levels.dat, the
fix ave/time file, read by its column names), the Young's modulus E_bulk of the packing, and the
bond strengths of the paper's range; writes modulus.png.  See docs/shear-cell.md "Bulk modulus"."""
import numpy as np, matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt

from meltable_post.readers.avetime import read_ave_time

d = read_ave_time("levels.dat")
sig, gap, pxx, pyy, pzz = d["v_sig"], d["v_gap"], d["v_pxx"], d["v_pyy"], d["v_pzz"]
gap_ref = gap[0]                       # gap at sigma = 1 (prepared state)
strain = (gap_ref - gap) / gap_ref     # compressive strain_yy
def branch(i0, i1, name):
    s, e = sig[i0:i1 + 1], strain[i0:i1 + 1]
    k, c = np.polyfit(e, s, 1)
    kx = np.polyfit(pyy[i0:i1 + 1], pxx[i0:i1 + 1], 1)[0]
    kz = np.polyfit(pyy[i0:i1 + 1], pzz[i0:i1 + 1], 1)[0]
    print(f"{name:32s} sigma {s.min():.2f}-{s.max():.2f}: M_oed = {k:7.1f} sigma; "
          f"dp_xx/dp_yy = {kx:.3f}, dp_zz/dp_yy = {kz:.3f}")
    return k, (kx + kz) / 2
res = {}
res["virgin load 1.00->1.10"] = branch(0, 5, "virgin load 1.00->1.10")
res["unload 1.10->0.90"] = branch(5, 15, "unload 1.10->0.90")
res["reload 0.90->1.10"] = branch(15, 25, "reload 0.90->1.10")
res["load 1.10->1.20"] = branch(25, 27, "load 1.10->1.20")
res["unload 1.20->1.00"] = branch(27, 31, "unload 1.20->1.00")
# local secant moduli about sigma = 1 on the unload/reload loop (0.9..1.1)
M, K = res["unload 1.10->0.90"][0], None
Mr, rr = res["reload 0.90->1.10"]
Mu, ru = res["unload 1.10->0.90"]
Mo = 0.5 * (Mr + Mu); r = 0.5 * (rr + ru)
nu = r / (1 + r)
E = Mo * (1 + nu) * (1 - 2 * nu) / (1 - nu)
print(f"M_oed (mean unload/reload, sigma 0.9-1.1) = {Mo:.1f} sigma; lateral ratio {r:.3f} -> nu = {nu:.3f}; "
      f"E_bulk = {E:.1f} sigma = {E/1e4:.4f} E_grain")
for f in (0.002, 0.01, 0.02):
    print(f"  sigma_U = {f*100:.1f} % of E_bulk = {f*E:.3f} sigma = {f*E/1e4:.3e} E_grain   (of M_oed: {f*Mo:.3f})")
# local power law of M with sigma (Hertz: 1/3)
Mhi = res["unload 1.20->1.00"][0]
print(f"M(1.0-1.2)/M(0.9-1.1) = {Mhi/Mo:.3f}  (Hertz sigma^(1/3) would give {(1.1/1.0)**(1/3):.3f})")
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
ax[0].plot(strain * 1e3, sig, "o-", ms=3)
for k, (i0, i1) in enumerate([(0, 5), (5, 15), (15, 25), (25, 27), (27, 31)]):
    ax[0].annotate(str(k + 1), (strain[i1] * 1e3, sig[i1]), fontsize=8)
ee = np.linspace(strain.min(), strain.max(), 10)
ax[0].plot(ee * 1e3, 1 + Mo * ee, "k--", lw=0.8, label=f"slope M_oed = {Mo:.0f} sigma")
ax[0].set_xlabel("strain_yy = (gap_0 - gap)/gap_0  [1e-3]"); ax[0].set_ylabel("sigma_yy / sigma")
ax[0].legend(); ax[0].set_title("oedometric staircase, 604-grain packing (seed 3)")
ax[1].plot(pyy, pxx, "o-", ms=3, label="p_xx"); ax[1].plot(pyy, pzz, "s-", ms=3, label="p_zz")
ax[1].set_xlabel("gouge virial p_yy"); ax[1].set_ylabel("lateral virial stress"); ax[1].legend()
ax[1].set_title(f"incremental lateral ratio {r:.2f} -> nu = {nu:.2f}")
fig.tight_layout(); fig.savefig("modulus.png", dpi=120)
