/* meltable: `pair_style gran model meltable tangential history [keywords]`.
 *
 * One complete granular pair style with its own pair loop, registered in
 * LIGGGHTS's granular factory under the hash of (meltable, history) by a
 * static registrar in pair_gran_meltable.cpp.  The physics is in
 * meltable_contact_kernel.h; this class only gathers per-atom and per-type
 * data, calls the kernel, and applies forces, torques and heat.
 *
 * Per-contact history (offsets fixed, names for compute pair/gran/local):
 *   0-2 shearx sheary shearz   tangential spring (Mindlin, as stock history)
 *   3   delta_b                bond overlap (driven by fix melt/layer)
 *   4   contact_radius         a = sqrt(R* delta)          (diagnostic)
 *   5   delta_s                solid overlap               (diagnostic)
 *   6   melt_involved          1 if D_i + D_j > 0          (diagnostic)
 *   7   dissipated_power       power this contact turned into heat at the last step
 *   8   tangential_stiffness   k_t of the last step (for the spring-energy bookkeeping)
 *   9-11  bond_shearx/y/z      bond shear displacement xi_b
 *   12-14 bond_rollx/y/z       bond bending rotation theta_r (perpendicular to n)
 *   15  bond_twist             bond twist angle theta_w (about n)
 *   16  bond_failure_index     Mohr-Coulomb failure index of the last step, in [0, 1)
 *   17  bond_energy            elastic energy of the bond springs at the last step
 *
 * Bonds (meltable_bond_kernel.h): shear, bending and twisting springs over
 * the bond disc, Mohr-Coulomb breakage with bondStrength (per type pair).
 * Every break is collected from all ranks after the pair loop, applied to
 * every copy of the pair (pairs keyed by their two atom tags, smaller
 * first), and kept as this step's event list for fix melt/layer.
 *
 * Per-atom: reads meltThickness (fix property/atom), writes dissipatedPower
 * (fix property/atom: half of every contact's dissipated power to each grain).
 * See docs/pair_gran_meltable.md. */
#ifndef PAIR_GRAN_MELTABLE_H
#define PAIR_GRAN_MELTABLE_H

#include <cstdint>
#include <string>
#include <vector>

#include "granular_pair_style.h"
#include "pointers.h"

namespace LAMMPS_NS {
class FixPropertyAtom;
class FixPropertyGlobal;
}

namespace LIGGGHTS {
namespace PairStyles {

class GranularMeltable : private LAMMPS_NS::Pointers, public IGranularPairStyle {
 public:
  enum HistorySlot {
    H_SHEAR = 0, H_DELTA_B = 3, H_CONTACT_RADIUS = 4, H_DELTA_S = 5,
    H_MELT = 6, H_POWER = 7, H_KT = 8, H_BOND_SHEAR = 9, H_BOND_ROLL = 12,
    H_BOND_TWIST = 15, H_BOND_FAILURE = 16, H_BOND_ENERGY = 17, H_COUNT = 18
  };
  /* one bond event: pair keyed by tags (tag_lo < tag_hi), contact point,
   * mode (meltable::bond::Mode for breaks) */
  struct BondEvent {
    int tag_lo, tag_hi, mode;
    double x[3];
    /* Eq. 3's elastic energy the break removed, U_n(delta_s, delta_b) -
     * U_n(delta_s, 0) (negative for a compressed bond): a ledger item */
    double normal_energy;
    int stretched;   /* broken by the stretch limit (gap > half the skin) */
  };
  enum ViscosityLaw { VISCOSITY_CONSTANT = 0, VISCOSITY_ARRHENIUS = 1 };
  /* a bit of the contact flag (unused by LIGGGHTS): the pair holds a bond or
   * bond-spring energy, so the loop evaluates it also when apart.  Set by
   * the pair loop and by fix melt/layer when a bond forms. */
  static const int kBondFlag = 1 << 20;

  GranularMeltable(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *parent, int64_t hash);
  ~GranularMeltable() override;

  void settings(int nargs, char **args, IContactHistorySetup *hsetup) override;
  void init_granular() override;
  void write_restart_settings(FILE *fp) override;
  void read_restart_settings(FILE *fp, int64_t hashcode) override;
  void compute_force(LAMMPS_NS::PairGran *pg, int eflag, int vflag, int addflag) override;

  int get_history_offset(const std::string hname) override;
  double stressStrainExponent() override { return 1.5; }
  int64_t hashcode() override { return hash_; }
  bool contact_match(const std::string mtype, const std::string model) override;

  /* hash of `model meltable tangential history` in LIGGGHTS's encoding */
  static int64_t model_hashcode();

  /* the instance serving this LAMMPS (NULL if none): fix melt/layer reads
   * the bond breaks of the last step through it */
  static GranularMeltable *instance(LAMMPS_NS::LAMMPS *lmp);
  /* breaks of time step bond_breaks_step(), the same list on every rank,
   * sorted by (tag_lo, tag_hi), one entry per pair */
  const std::vector<BondEvent> &bond_breaks() const { return breaks_; }
  LAMMPS_NS::bigint bond_breaks_step() const { return breaks_step_; }
  /* E* = 4/3 Y_eff of a type pair (model Eq. 4), valid after init */
  double effective_modulus(int itype, int jtype) const;

 private:
  void require_positive_per_type(const char *name, const double *values, bool allow_zero);
  double contact_viscosity(int i, int j, int itype, int jtype) const;
  void read_bond_parameters();
  void synchronise_bond_breaks(LAMMPS_NS::PairGran *pg, double *power_atom);
  void restore_separated_bonds(LAMMPS_NS::PairGran *pg);
  void clear_bond_springs(double *hist) const;

  LAMMPS_NS::PairGran *parent_;
  int64_t hash_;
  int history_offset_;            /* first slot of this style's history */

  /* settings */
  bool tangential_damping_;
  bool bond_damping_;
  bool bond_springs_;             /* shear, bending, twisting springs of bonds */
  int viscosity_law_;

  /* bonds: strength sigma_U and shear-to-normal stiffness ratio per type
   * pair (1-based, [i][j]); +inf strength = never breaks */
  std::vector<std::vector<double> > bond_strength_, bond_shear_ratio_;
  bool bond_strength_given_;
  std::vector<BondEvent> my_breaks_;   /* this rank, this step */
  std::vector<BondEvent> breaks_;      /* all ranks, step breaks_step_ */
  LAMMPS_NS::bigint breaks_step_;
  bool warned_stretch_;

  /* per-type data (LIGGGHTS registry; 1-based type index) */
  double **yeff_, **geff_, **betaeff_, **coeff_frict_;
  const double *melt_viscosity_;        /* meltViscosity peratomtype */
  const double *activation_temp_;       /* meltViscosityActivationTemperature (arrhenius) */
  const double *reference_temp_;        /* meltViscosityReferenceTemperature (arrhenius) */
  double viscous_factor_;         /* meltViscousFactor scalar, default 1 */

  /* per-atom fixes */
  LAMMPS_NS::FixPropertyAtom *fix_melt_;
  LAMMPS_NS::FixPropertyAtom *fix_power_;
  LAMMPS_NS::FixPropertyAtom *fix_temp_;
};

}  // namespace PairStyles
}  // namespace LIGGGHTS

#endif
